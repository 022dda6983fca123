#pragma once
// controller: the decoupled law (hexapod::control::DecoupledController) on every platform
// state; safe on its own.
//   reads:   hexapod/PlatformState (trigger, loop QoS; the law runs on the DDS listener thread,
//            a hand-over to another thread costs a wake per sample), hexapod/Setpoint (latest)
//   writes:  hexapod/ActuatorCommand (one per platform state, plus on its own timer when the
//            inputs go stale), hexapod/Health
// Safe state (mode BRAKE): platform state older than state_timeout_ms or setpoint older than
// setpoint_timeout_ms (checked when they can turn stale, then every check_period_ms) brake at once
// and latch after stale_fault_after_ms (control::InputSupervisor); invalid pose, following error,
// bad conditioning latch at once (the law). A rising edge of Setpoint.enable clears the fault and
// enables again (control::followEnable). The decisions live in common/control.
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/supervisor.hpp"
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"

#include <memory>

namespace hexapod::services {

struct ControllerParams {
  control::DecoupledParams law;
  /// Wall-clock staleness: timeouts and when a stale input latches the fault (common/control).
  control::SupervisorParams supervisor;
  double check_period_ms = 0.5;
  double period_s = 1e-3;
};

ControllerParams loadControllerConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

class Controller {
 public:
  Controller(dds::Node& node, const dds::ServiceContext& ctx, const ControllerParams& params);
  ~Controller();
  void run();  ///< the staleness timer, until stop()
  void stop();

 private:
  void onState(const msg::PlatformState& s);  ///< DDS listener thread
  void cycle(bool fresh_state);               ///< inside gate_
  /// How long the loop may sleep before an input can turn stale or a keep-alive is due
  /// (at least `check`; exactly `check` while an input is missing or stale).
  std::chrono::nanoseconds nextCheck(std::chrono::nanoseconds check) const;

  ControllerParams params_;
  control::DecoupledController law_;
  control::InputSupervisor supervisor_;
  dds::ServiceHealth health_;
  dds::ListenerGate gate_;    // onState and the timer, between construction and stop()
  std::uint64_t states_ = 0;  // platform states received
  bool haveState() const { return states_ > 0; }
  dds::Mailbox<msg::Setpoint> setpoint_box_;
  std::unique_ptr<dds::Reader<msg::PlatformState>> state_in_;  // input (trigger)
  std::unique_ptr<dds::Reader<msg::Setpoint>> setpoint_in_;    // input (latest)
  std::unique_ptr<dds::Writer<msg::ActuatorCommand>> out_;     // output
  dds::StopFlag stop_;
  std::uint64_t t0_ = 0;
  bool lockstep_ = false;
  msg::PlatformState state_;
  msg::Setpoint setpoint_;
  bool have_setpoint_ = false, last_enable_ = false;
  msg::ActuatorCommand cmd_;
  std::uint64_t last_publish_ns_ = 0;
  bool last_cycle_ran_ = false;  // the last wake found every input fresh
};

}  // namespace hexapod::services
