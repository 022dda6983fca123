#pragma once
// actuator_io: hands every ActuatorCommand to the actuator driver and publishes what was applied.
//   reads:   hexapod/ActuatorCommand (trigger, loop QoS; written to the driver on the DDS
//            listener thread, no hand-over: one wake per sample less), the driver's status
//   writes:  the driver (simulation: hexapod/sim/ActuatorDrive), hexapod/ActuatorFeedback,
//            hexapod/Health
// Checks, health and watchdog: io::ActuatorOutput (common/io): every command checked (mode,
// controller state, finite, |force| <= force_limit_n, sequence against the drive's hardware
// cycle) and refused (counted, not written) when bad; the drives' health (applied vs lagged
// demand, saturation, silence) and the own stall latch a fault that brakes at once; no
// accepted command for command_timeout_ms -> brake by itself (the amplifier watchdog).
// Every age is on this process's monotonic clock. See README.md.
#include "actuator_cycle.hpp"
#include "actuator_driver.hpp"
#include "hexapod/dds/service.hpp"

#include <chrono>
#include <memory>

namespace hexapod::services {

struct ActuatorIoParams {
  std::string driver = "sim";
  io::ActuatorLimits limits;  ///< force limit, watchdog timeout (common/io)
};

ActuatorIoParams loadActuatorIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

class ActuatorIo {
 public:
  ActuatorIo(dds::Node& node, const dds::ServiceContext& ctx, const ActuatorIoParams& params);
  ~ActuatorIo();
  void run();  ///< the watchdog, until stop(); then brakes
  void stop();

 private:
  void onCommand(const msg::ActuatorCommand& c, std::uint64_t writer);  ///< DDS listener thread
  void apply(const msg::ActuatorCommand& c, std::uint64_t writer);      ///< inside gate_
  void logChanges();  ///< inside gate_: Health, latch log lines

  ActuatorIoParams params_;
  dds::ServiceHealth health_;
  std::unique_ptr<io::ActuatorDriver> driver_;  // output (hardware)
  ActuatorCycle cycle_;                         // limiting, watchdog, feedback (inside gate_)
  dds::ListenerGate gate_;  // onCommand and the watchdog, between construction and stop()
  std::uint64_t commands_ = 0;
  double last_refusal_log_s_ = -1e9;                         // s, monotonic
  std::unique_ptr<dds::Reader<msg::ActuatorCommand>> in_;    // input
  std::unique_ptr<dds::Writer<msg::ActuatorFeedback>> out_;  // output
  dds::StopFlag stop_;
};

}  // namespace hexapod::services
