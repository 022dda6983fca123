#include "hexapod/control/supervisor.hpp"

#include "checks.hpp"

namespace hexapod::control {

void validate(const SupervisorParams& p) {
  detail::requirePositive(p.state_timeout, "SupervisorParams.state_timeout (s)");
  detail::requirePositive(p.setpoint_timeout, "SupervisorParams.setpoint_timeout (s)");
  detail::requirePositive(p.stale_fault_after, "SupervisorParams.stale_fault_after (s)");
}

InputSupervisor::InputSupervisor(const SupervisorParams& p) : params_(p) { validate(params_); }

SupervisorDecision InputSupervisor::decide(double now, double state_age, double setpoint_age,
                                           bool enabled) noexcept {
  // NaN ages count as stale (!(age <= timeout)).
  const bool state_stale = !(state_age <= params_.state_timeout);
  const bool setpoint_stale = !(setpoint_age <= params_.setpoint_timeout);
  if (!enabled || (!state_stale && !setpoint_stale)) {
    stale_ = false;
    return {};
  }
  if (!stale_) {
    stale_ = true;
    stale_since_ = now;
  }
  const FaultCode why = state_stale ? FaultCode::StaleSensors : FaultCode::StaleSetpoint;
  const bool latch = !(now - stale_since_ < params_.stale_fault_after);
  return {latch ? InputAction::Latch : InputAction::Hold, why};
}

}  // namespace hexapod::control
