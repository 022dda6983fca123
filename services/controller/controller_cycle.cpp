#include "controller_cycle.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::services {

ControllerCycle::ControllerCycle(const ControllerParams& params, bool lockstep)
    : params_(params), law_(params.law), supervisor_(params.supervisor), lockstep_(lockstep) {}

void ControllerCycle::onState(const msg::PlatformState& s) {
  state_ = s;  // copy-assignment: the reason string reuses its capacity
  ++states_;
}

void ControllerCycle::onFeedback(const msg::ActuatorFeedback& f) noexcept {
  actuator_fault_ = f.fault_code();
  actuator_fault_seq_ = f.header().source_seq();
}

ControllerStep ControllerCycle::cycle(std::uint64_t now_ns, bool fresh_state,
                                      const msg::Setpoint* setpoint) {
  ControllerStep step;
  if (setpoint) {
    setpoint_ = *setpoint;
    have_setpoint_ = true;
  }
  // Enable follows the planner's setpoint: a rising edge clears a latched fault and enables.
  step.edge_from = law_.state();
  step.edge = control::followEnable(law_, have_setpoint_ && setpoint_.enable(), last_enable_);
  step.edge_to = law_.state();
  if (step.edge && step.edge_to == control::ControllerState::Enabled)
    enabled_seq_ = haveState() ? state_.header().source_seq() : 0;

  // Staleness on the wall clock, judged on every wake (arrival or timer).
  auto age = [&](std::uint64_t t) {
    return t == 0 ? INFINITY : t > now_ns ? 0.0 : static_cast<double>(now_ns - t) * 1e-9;
  };
  const double state_age = haveState() ? age(state_.header().source_time_ns()) : INFINITY;
  const double sp_age = have_setpoint_ ? age(setpoint_.header().publish_time_ns()) : INFINITY;
  const auto decision = supervisor_.decide(static_cast<double>(now_ns) * 1e-9, state_age, sp_age,
                                           law_.state() == control::ControllerState::Enabled);
  const bool stale = decision.action != control::InputAction::Run;
  last_cycle_ran_ = !stale;
  // Keep-alive every 10 ms in real time so actuator_io always hears a recent command (not in
  // lockstep: there every command answers one simulator step, and a keep-alive with an old
  // sequence could overwrite the answer in actuator_io's mailbox).
  const bool keep_alive = !lockstep_ && now_ns - last_publish_ns_ >= 10'000'000;
  if (!fresh_state && !step.edge && !stale && !keep_alive) return step;

  const auto before = law_.state();
  // actuator_io braked by itself already; the law follows (integrators stop, BRAKE) and
  // stays there until the TCS clears and enables.
  if (actuator_fault_ != 0 && actuator_fault_seq_ >= enabled_seq_)
    law_.enterSafeState(control::FaultCode::ActuatorFault);
  if (decision.action == control::InputAction::Latch) {
    law_.enterSafeState(decision.reason);
  } else if (decision.action == control::InputAction::Run && fresh_state && haveState()) {
    // The law runs on the sample clock (sequence x period): dt is the sampling period, not the
    // jitter of arrival times, and identical in real time and lockstep. Staleness is judged
    // above on the wall clock, so the law's own timeout checks see age 0.
    control::DecoupledInput in;
    in.sensor_time = static_cast<double>(state_.header().source_seq()) * params_.period_s;
    in.now = in.sensor_time;
    in.setpoint_time = in.sensor_time;
    for (int n = 0; n < 6; ++n) in.measured_lengths(n) = state_.sensor_lengths_m()[n];
    in.sensors_ok = state_.valid();
    in.pose_valid = state_.valid();
    const auto& p = state_.pose().position_m();
    const auto& q = state_.pose().quaternion();
    in.pose.position = Eigen::Vector3d(p[0], p[1], p[2]);
    in.pose.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (have_setpoint_) {
      for (int n = 0; n < 6; ++n) {
        in.desired_lengths(n) = setpoint_.sensor_lengths_m()[n];
        in.desired_rates(n) = setpoint_.sensor_velocity_mps()[n];
      }
    } else {
      in.desired_lengths = in.measured_lengths;
    }
    law_.update(in);
  }
  const control::ActuatorCommand& c = law_.command();
  const auto after = law_.state();
  step.faulted = after == control::ControllerState::Fault && before != after;
  cmd_.header().source_time_ns(haveState() ? state_.header().source_time_ns() : 0);
  cmd_.header().source_seq(haveState() ? state_.header().source_seq() : 0);
  cmd_.mode(control::outputMode(c, after, decision.action) == control::ActuatorMode::Force
                ? msg::ACTUATOR_FORCE
                : msg::ACTUATOR_BRAKE);
  for (int n = 0; n < 6; ++n) cmd_.force_n()[n] = c.force(n);
  cmd_.state(static_cast<std::uint32_t>(after));
  cmd_.fault_code(static_cast<std::uint32_t>(law_.fault()));
  cmd_.input_stale(!fresh_state);
  last_publish_ns_ = now_ns;
  step.command = &cmd_;
  return step;
}

dds::HealthStatus ControllerCycle::health() const noexcept {
  switch (law_.state()) {
    case control::ControllerState::Enabled:
      return {msg::STATE_ENABLED, msg::REASON_NONE, 0, {}};
    case control::ControllerState::Disabled:
      if (haveState()) return {msg::STATE_DISABLED, msg::REASON_NONE, 0, {}};
      return {msg::STATE_DISABLED, msg::REASON_WAITING_FOR_INPUT, 0, "no platform state"};
    case control::ControllerState::Fault:
      break;
  }
  return {msg::STATE_FAULT, msg::REASON_CONTROL_FAULT, static_cast<std::uint32_t>(law_.fault()),
          control::toString(law_.fault())};
}

std::chrono::nanoseconds ControllerCycle::nextCheck(std::chrono::nanoseconds check,
                                                    std::uint64_t now_ns) const {
  if (!haveState() || !have_setpoint_ || !last_cycle_ran_) return check;
  // Wall-clock instants at which the state or the setpoint turns stale, or a keep-alive is due.
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  const std::int64_t now = static_cast<std::int64_t>(now_ns);
  std::int64_t due =
      static_cast<std::int64_t>(state_.header().source_time_ns()) + ns(params_.law.sensor_timeout);
  due = std::min(due, static_cast<std::int64_t>(setpoint_.header().publish_time_ns()) +
                          ns(params_.law.setpoint_timeout));
  if (!lockstep_) due = std::min(due, static_cast<std::int64_t>(last_publish_ns_) + 10'000'000);
  return std::max(check, std::chrono::nanoseconds(due - now));
}

msg::ActuatorCommand& ControllerCycle::stopCommand() {
  law_.enterSafeState(control::FaultCode::Commanded);
  cmd_.mode(msg::ACTUATOR_BRAKE);
  cmd_.state(static_cast<std::uint32_t>(law_.state()));
  cmd_.fault_code(static_cast<std::uint32_t>(law_.fault()));
  return cmd_;
}

}  // namespace hexapod::services
