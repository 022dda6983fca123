#pragma once
// actuator_io's per-command logic without DDS: an ActuatorCommand in, io::ActuatorOutput's
// limiting and watchdog (common/io) in front of the driver, the ActuatorFeedback message and
// the Health status out. No allocation per command
// (tests/unit/services/test_cycle_allocations.cpp).
#include "hexapod/dds/health_status.hpp"
#include "hexapod/io/actuator.hpp"

#include <hexapod/idl/ActuatorCommand.h>
#include <hexapod/idl/ActuatorFeedback.h>

namespace hexapod::services {

class ActuatorCycle {
 public:
  ActuatorCycle(io::ActuatorDriver& driver, const io::ActuatorLimits& limits);  ///< validates
  /// Limits the command and writes it to the driver; false when a non-finite force braked.
  bool apply(const msg::ActuatorCommand& c, double now_s);
  /// io::ActuatorOutput::watchdog: true when it braked (Health says so, feedback is due).
  bool watchdog(double now_s);
  void brake() { output_.brake(); }
  /// What was applied, with the driver's status when it has one.
  msg::ActuatorFeedback& feedback();
  dds::HealthStatus health() const noexcept { return health_; }

 private:
  io::ActuatorOutput output_;
  msg::ActuatorFeedback fb_;
  dds::HealthStatus health_{msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, {}};
};

}  // namespace hexapod::services
