#pragma once
// The controller service's input supervision, without DDS: what it does when its inputs
// (platform state, setpoint) go stale, and how the enable request drives a
// law's lifecycle. The laws check staleness on the sample clock themselves; this is the
// receiver's side the service runs on every wake (sample arrival or its own check timer), on
// ages measured from each sample's arrival on the service's own monotonic clock.
#include "hexapod/control/safety.hpp"

namespace hexapod::control {

struct SupervisorParams {
  double state_timeout = 4e-3;     ///< s, newest platform state older than this: stale
  double setpoint_timeout = 5e-3;  ///< s, newest setpoint older than this: stale
  /// s, stale for longer than this latches the fault; a shorter gap (a scheduler stall) only
  /// holds (brakes) and the loop resumes when fresh samples return.
  double stale_fault_after = 0.05;
};
/// Throws std::invalid_argument naming the field.
void validate(const SupervisorParams& p);

enum class InputAction : std::uint8_t {
  Run,    ///< inputs fresh: run the law on a new sample
  Hold,   ///< inputs stale: command Brake now, do not latch (yet)
  Latch,  ///< stale for stale_fault_after: enter the law's safe state (latched fault)
};

struct SupervisorDecision {
  InputAction action = InputAction::Run;
  FaultCode reason = FaultCode::None;  ///< StaleSensors or StaleSetpoint when not Run
};

class InputSupervisor {
 public:
  explicit InputSupervisor(const SupervisorParams& p);  ///< validates (throws)
  /// `now` s; ages in s (use INFINITY for an input never received); `enabled`: the law is
  /// Enabled (a disabled or faulted law is braking anyway: never stale then).
  SupervisorDecision decide(double now, double state_age, double setpoint_age,
                            bool enabled) noexcept;
  const SupervisorParams& params() const noexcept { return params_; }

 private:
  SupervisorParams params_;
  bool stale_ = false;
  double stale_since_ = 0;
};

/// The mode to send: Force only when the law commands force, is Enabled and the inputs are
/// not held.
inline ActuatorMode outputMode(const ActuatorCommand& c, ControllerState s,
                               InputAction a) noexcept {
  return c.mode == ActuatorMode::Force && s == ControllerState::Enabled && a == InputAction::Run
             ? ActuatorMode::Force
             : ActuatorMode::Brake;
}

/// Follows an enable request (level) on a law with enable()/disable()/clearFault()/state():
/// a rising edge clears a latched fault and enables, a falling edge disables. `last` holds
/// the previous level. Returns true on an edge.
template <class Law>
bool followEnable(Law& law, bool request, bool& last) noexcept {
  const bool edge = request != last;
  if (request && !last) {
    if (law.state() == ControllerState::Fault) law.clearFault();
    law.enable();
  } else if (!request && last) {
    law.disable();
  }
  last = request;
  return edge;
}

}  // namespace hexapod::control
