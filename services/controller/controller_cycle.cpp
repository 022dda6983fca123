#include "controller_cycle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexapod::services {

namespace {
// Sensor samples a setpoint may be behind the state and still be carried forward to it.
constexpr std::uint64_t kMaxSetpointLag = 4;
}  // namespace

ControllerCycle::ControllerCycle(const ControllerParams& params, bool lockstep)
    : params_(params),
      law_(params.law),
      supervisor_(params.supervisor),
      setpoint_checker_(params.law.sensors, params.setpoint_checks),
      state_checker_(params.law.sensors, params.state_checks),
      lockstep_(lockstep) {
  if (params.telescope) {
    follower_.emplace(*params.telescope);  // validates (std::invalid_argument)
    law_.setGravity(follower_->gravity());
  }
  reportTelescope(0);
}

double ControllerCycle::telescopeClock(std::int64_t now_ns) const noexcept {
  // Lockstep: the simulated time of the newest applied state (the simulator stamps the same
  // samples on the same clock, so plant and feed-forward follow one elevation whatever the
  // host's speed); real time: this process's steady clock.
  if (lockstep_)
    return haveState() ? static_cast<double>(state_.header().source_seq()) * params_.period_s : 0.0;
  return static_cast<double>(now_ns) * 1e-9;
}

void ControllerCycle::onTelescope(const msg::TelescopeState& s, std::int64_t arrival_ns) noexcept {
  if (follower_) follower_->onSample(s.elevation_rad(), telescopeClock(arrival_ns));
}

void ControllerCycle::reportTelescope(std::int64_t now_ns) {
  constexpr double kDeg = 180.0 / M_PI;
  if (!follower_) {
    if (telescope_reported_) return;
    telescope_reported_ = true;
    const auto r =
        fmt::format_to_n(telescope_text_, sizeof telescope_text_ - 1,
                         "elevation {:.2f} deg (fixed by configuration)", params_.elevation * kDeg);
    *r.out = '\0';
  } else {
    const control::TelescopeFollower& f = *follower_;
    const bool stale = f.stale(), received = f.received();
    const double el = f.elevation();
    const bool moved = std::abs(el - telescope_reported_elevation_) * kDeg >= 0.005;
    const bool due = now_ns - telescope_report_ns_ >= 1'000'000'000;
    if (telescope_reported_ && stale == telescope_stale_reported_ &&
        received == telescope_received_reported_ && !(moved && due))
      return;
    telescope_reported_ = true;
    telescope_stale_reported_ = stale;
    telescope_received_reported_ = received;
    telescope_reported_elevation_ = el;
    telescope_report_ns_ = now_ns;
    const auto r =
        !received ? fmt::format_to_n(telescope_text_, sizeof telescope_text_ - 1,
                                     "elevation {:.2f} deg (configured; no TelescopeState yet)",
                                     el * kDeg)
        : stale   ? fmt::format_to_n(telescope_text_, sizeof telescope_text_ - 1,
                                     "elevation {:.2f} deg held (TelescopeState stale {:.1f} s)",
                                     el * kDeg, f.age())
                  : fmt::format_to_n(telescope_text_, sizeof telescope_text_ - 1,
                                     "elevation {:.2f} deg live (TelescopeState)", el * kDeg);
    *r.out = '\0';
  }
  rebuildHealthText();
}

void ControllerCycle::rebuildHealthText() noexcept {
  const std::string_view refusals = refusalText();
  const auto r = refusals.empty()
                     ? fmt::format_to_n(health_text_, sizeof health_text_ - 1, "{}",
                                        std::string_view(telescope_text_))
                     : fmt::format_to_n(health_text_, sizeof health_text_ - 1, "{}; {}", refusals,
                                        std::string_view(telescope_text_));
  *r.out = '\0';
}

control::StateUse ControllerCycle::onState(const msg::PlatformState& s, std::int64_t arrival_ns,
                                           std::uint64_t writer) {
  control::StateSample c;
  c.meta = {s.header().source_seq(), writer, arrival_ns};
  c.valid = s.valid();
  const auto& p = s.pose().position_m();
  const auto& q = s.pose().quaternion();
  c.position = Eigen::Vector3d(p[0], p[1], p[2]);
  c.quaternion = Eigen::Vector4d(q[0], q[1], q[2], q[3]);
  for (int n = 0; n < 6; ++n) c.lengths(n) = s.sensor_lengths_m()[n];
  const control::StateUse use = state_checker_.check(c);
  if (use == control::StateUse::Refused) {
    refusal_pending_ = true;
    last_refused_setpoint_ = false;
    return use;
  }
  state_arrival_ns_ = arrival_ns;  // a re-sent step is news that the sender is alive
  if (use == control::StateUse::Apply) {
    state_ = s;  // copy-assignment: the reason string reuses its capacity
    ++states_;
  }
  return use;
}

void ControllerCycle::onFeedback(const msg::ActuatorFeedback& f) noexcept {
  actuator_fault_ = f.fault_code();
  actuator_fault_seq_ = f.header().source_seq();
}

bool ControllerCycle::onSetpoint(const msg::Setpoint& s, std::int64_t arrival_ns,
                                 std::uint64_t writer) {
  control::SetpointSample c;
  c.meta = {s.header().source_seq(), writer, arrival_ns};
  c.enable = s.enable();
  const auto& p = s.pose().position_m();
  const auto& q = s.pose().quaternion();
  c.position = Eigen::Vector3d(p[0], p[1], p[2]);
  c.quaternion = Eigen::Vector4d(q[0], q[1], q[2], q[3]);
  for (int n = 0; n < 6; ++n) {
    c.lengths(n) = s.sensor_lengths_m()[n];
    c.rates(n) = s.sensor_velocity_mps()[n];
  }
  if (!setpoint_checker_.check(c).ok()) {
    refusal_pending_ = true;
    last_refused_setpoint_ = true;
    return false;
  }
  setpoint_ = s;
  setpoint_arrival_ns_ = arrival_ns;
  have_setpoint_ = true;
  return true;
}

ControllerStep ControllerCycle::cycle(std::int64_t now_ns, bool fresh_state) {
  ControllerStep step;
  // Enable follows the planner's setpoint: a rising edge clears a latched fault and enables.
  // The level of the very first setpoint is no edge (enable_level_known_).
  step.edge_from = law_.state();
  const bool enable_request = have_setpoint_ && setpoint_.enable();
  if (have_setpoint_ && !enable_level_known_) {
    last_enable_ = enable_request;
    enable_level_known_ = true;
  }
  step.edge = control::followEnable(law_, enable_request, last_enable_);
  step.edge_to = law_.state();
  if (step.edge && step.edge_to == control::ControllerState::Enabled)
    enabled_seq_ = haveState() ? state_.header().source_seq() : 0;

  // Staleness from the arrivals on this process's monotonic clock, judged on every wake
  // (arrival or timer): no stamp of another process is compared with this clock.
  auto age = [&](std::int64_t t) {
    return now_ns < t ? 0.0 : static_cast<double>(now_ns - t) * 1e-9;
  };
  const double state_age = haveState() ? age(state_arrival_ns_) : INFINITY;
  const double sp_age = have_setpoint_ ? age(setpoint_arrival_ns_) : INFINITY;
  const auto decision = supervisor_.decide(static_cast<double>(now_ns) * 1e-9, state_age, sp_age,
                                           law_.state() == control::ControllerState::Enabled);
  // Its own stall (SIGSTOP, a host stall longer than the stale latch): the inputs queued
  // meanwhile arrive looking fresh on this clock, so only the gap between its own wakes (at
  // most a keep-alive period apart while it runs) shows it. Latched like a stale input.
  const bool own_stall = !lockstep_ && last_wake_ns_ != 0 &&
                         now_ns - last_wake_ns_ >
                             static_cast<std::int64_t>(params_.supervisor.stale_fault_after * 1e9);
  last_wake_ns_ = now_ns;
  const bool stale = decision.action != control::InputAction::Run || own_stall;
  last_cycle_ran_ = !stale;
  reportRefusals(now_ns, step);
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
  if (own_stall && law_.state() == control::ControllerState::Enabled) {
    law_.enterSafeState(control::FaultCode::OwnStall);
  } else if (decision.action == control::InputAction::Latch) {
    law_.enterSafeState(decision.reason);
  } else if (decision.action == control::InputAction::Run && fresh_state && haveState()) {
    if (follower_) {  // the live elevation: ramped, held when the stream stops
      follower_->update(telescopeClock(now_ns));
      law_.setGravity(follower_->gravity());
    }
    // The law runs on the sample clock (sequence x period): dt is the sampling period, not the
    // jitter of arrival times, and identical in real time and lockstep. Staleness is judged
    // above on the arrivals, so the law's own timeout checks see age 0.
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
      // The planner answers the same sensor sample the estimator does (lockstep: its setpoint
      // names it in source_seq), so the setpoint of sample k can arrive before or after the
      // state of k: used as it is, the law's error would step by the setpoint's motion of one
      // period each time that race flips. Evaluated at the state's sample, it does not.
      const std::uint64_t at = state_.header().source_seq(), of = setpoint_.header().source_seq();
      const double lead = of != 0 && at > of && at - of <= kMaxSetpointLag
                              ? static_cast<double>(at - of) * params_.period_s
                              : 0.0;
      for (int n = 0; n < 6; ++n) {
        in.desired_rates(n) = setpoint_.sensor_velocity_mps()[n];
        in.desired_lengths(n) = setpoint_.sensor_lengths_m()[n] + in.desired_rates(n) * lead;
      }
    } else {
      in.desired_lengths = in.measured_lengths;
    }
    law_.update(in);
  }
  if (follower_ && !(decision.action == control::InputAction::Run && fresh_state && haveState()))
    follower_->update(telescopeClock(now_ns));  // stale or braked: still ages
  reportTelescope(now_ns);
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

void ControllerCycle::reportRefusals(std::int64_t now_ns, ControllerStep& step) {
  if (!refusal_pending_) return;
  // The first refusal at once, then at most one report a second: a flood of garbage must not
  // become a flood of log lines and Health samples.
  if (reported_refusals_ > 0 && now_ns - last_refusal_report_ns_ < 1'000'000'000) return;
  refusal_pending_ = false;
  last_refusal_report_ns_ = now_ns;
  const std::uint64_t sp = setpoint_checker_.refused(), st = state_checker_.refused();
  reported_refusals_ = sp + st;
  char last[112];
  const bool setpoint_last = last_refused_setpoint_;
  control::describe(setpoint_last ? setpoint_checker_.lastRefusal() : state_checker_.lastRefusal(),
                    last, sizeof last);
  const auto r = fmt::format_to_n(refusal_text_, sizeof refusal_text_ - 1,
                                  "refused {} setpoints, {} states; last: {} {}", sp, st,
                                  setpoint_last ? "setpoint" : "state", last);
  *r.out = '\0';
  step.refusal_log = refusal_text_;
  rebuildHealthText();
}

dds::HealthStatus ControllerCycle::health() const noexcept {
  switch (law_.state()) {
    case control::ControllerState::Enabled:
      return {msg::STATE_ENABLED, msg::REASON_NONE, 0, std::string_view(health_text_)};
    case control::ControllerState::Disabled:
      if (haveState())
        return {msg::STATE_DISABLED, msg::REASON_NONE, 0, std::string_view(health_text_)};
      return {msg::STATE_DISABLED, msg::REASON_WAITING_FOR_INPUT, 0, "no platform state"};
    case control::ControllerState::Fault:
      break;
  }
  return {msg::STATE_FAULT, msg::REASON_CONTROL_FAULT, static_cast<std::uint32_t>(law_.fault()),
          control::toString(law_.fault())};
}

std::chrono::nanoseconds ControllerCycle::nextCheck(std::chrono::nanoseconds check,
                                                    std::int64_t now_ns) const {
  if (!haveState() || !have_setpoint_ || !last_cycle_ran_) return check;
  // Instants (steady clock) at which the state or the setpoint turns stale, or a keep-alive is
  // due.
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  std::int64_t due = state_arrival_ns_ + ns(params_.law.sensor_timeout);
  due = std::min(due, setpoint_arrival_ns_ + ns(params_.law.setpoint_timeout));
  if (!lockstep_) due = std::min(due, last_publish_ns_ + 10'000'000);
  return std::max(check, std::chrono::nanoseconds(due - now_ns));
}

msg::ActuatorCommand& ControllerCycle::stopCommand() {
  law_.enterSafeState(control::FaultCode::Commanded);
  cmd_.mode(msg::ACTUATOR_BRAKE);
  cmd_.state(static_cast<std::uint32_t>(law_.state()));
  cmd_.fault_code(static_cast<std::uint32_t>(law_.fault()));
  return cmd_;
}

}  // namespace hexapod::services
