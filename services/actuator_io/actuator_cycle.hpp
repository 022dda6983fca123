#pragma once
// actuator_io's per-command logic without DDS: an ActuatorCommand in, io::ActuatorOutput's
// checks, health latch and watchdog (common/io) in front of the driver, the ActuatorFeedback
// message and the Health status out. No allocation per command
// (tests/unit/services/test_cycle_allocations.cpp).
#include "hexapod/dds/health_status.hpp"
#include "hexapod/io/actuator.hpp"

#include <hexapod/idl/ActuatorCommand.h>
#include <hexapod/idl/ActuatorFeedback.h>

#include <array>
#include <cstdint>

namespace hexapod::services {

class ActuatorCycle {
 public:
  ActuatorCycle(io::ActuatorDriver& driver, const io::ActuatorLimits& limits);  ///< validates
  /// Checks the command and writes it to the driver (or refuses it); `now_s` on the
  /// receiver's monotonic clock. Returns why it was refused (None: applied).
  /// `writer`: an id of the DDS writer (dds::writerId; 0: unknown).
  io::Refusal apply(const msg::ActuatorCommand& c, double now_s, std::uint64_t writer = 0);
  /// io::ActuatorOutput::watchdog: true when it braked (Health says so, feedback is due).
  bool watchdog(double now_s);
  void brake() { output_.brake(); }
  /// What was applied, with the driver's status when it has one, and the latched fault.
  msg::ActuatorFeedback& feedback();
  dds::HealthStatus health() const noexcept { return health_; }
  /// The fault latch changed in the last apply/watchdog (worth a log line).
  bool faultChanged() const noexcept { return fault_changed_; }
  const io::ActuatorOutput& output() const noexcept { return output_; }

 private:
  void updateHealth(bool watchdog_braked);

  io::ActuatorOutput output_;
  msg::ActuatorFeedback fb_;
  dds::HealthStatus health_{msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, {}};
  std::array<char, 128> text_{};  // the fault's text, rewritten only when the latch changes
  std::uint64_t seen_changes_ = 0;
  bool fault_changed_ = false;
};

}  // namespace hexapod::services
