// Planner: the public face, states and the transitions between them (stop, fault, end of a
// command). The command handlers are planner_commands.cpp, the control period planner_step.cpp.
#include "planner_impl.hpp"

#include <algorithm>
#include <stdexcept>

namespace hexapod::tcs {

void Setpoint::holdAt(const Pose& p, const UserFrame& frame) {
  target = p.canonical();
  target_user = frame.fromBase(target);
  current = PoseSample{};
  current.pose = target;
  current.s = 1;
  current.done = true;
  motion.reset();
}

Planner::Impl::Impl(const PlannerConfig& c)
    : cfg((validateConfig(c), c)),
      checker(c.geometry, c.max_sensor_condition),
      frame(c.geometry.home, c.geometry.pivot),
      limits(c.initial_limits) {
  tracking.stream = TrackInterpolator(c.tracking);
  holdAt(c.geometry.home);
  if (c.compensation) comp.emplace(*c.compensation);  // validates (std::invalid_argument)
}

// ---------------------------------------------------------------- states and transitions

bool Planner::Impl::enabled() const {
  return state != PlannerState::Disabled && state != PlannerState::Fault;
}

bool Planner::Impl::moving() const {
  return state == PlannerState::Moving || state == PlannerState::Tracking ||
         state == PlannerState::Stopping;
}

void Planner::Impl::setState(PlannerState to, std::uint64_t cmd, const std::string& text) {
  if (to == state) return;
  log.event(state, to, cmd, text, now);
  state = to;
}

void Planner::Impl::endActive(AckResult res, const std::string& reason) {
  if (!owed.active.active()) return;
  ack(owed.active, res, reason);
  owed.active = {};
}

void Planner::Impl::endSettling(const std::string& superseded_by) {
  if (!owed.settling.active()) return;
  if (inPosition())
    ack(owed.settling, AckResult::Completed);
  else
    ack(owed.settling, AckResult::Failed,
        "not in position when " + superseded_by + ": " + positionError());
  owed.settling = {};
}

bool Planner::Impl::inPosition() const {
  if (!seen.estimate || !enabled() || moving()) return false;
  const double dt = (seen.estimate->toBase(frame.pivot()) - sp.target.toBase(frame.pivot())).norm();
  return dt <= cfg.in_position_translation &&
         rotationDistance(*seen.estimate, sp.target) <= cfg.in_position_rotation;
}

MotionPlan Planner::Impl::planOf(const Motion& m, double elapsed) const {
  const double t = std::clamp(elapsed, 0.0, m.duration());
  const Pose from = m.sample(t).pose;
  const Pose goal = m.goal();
  return MotionPlan{m.duration() - t,
                    (goal.toBase(frame.pivot()) - from.toBase(frame.pivot())).norm(),
                    rotationDistance(from, goal)};
}

std::string Planner::Impl::positionError() const {
  if (!seen.estimate) return "no valid pose estimate";
  const double dt = (seen.estimate->toBase(frame.pivot()) - sp.target.toBase(frame.pivot())).norm();
  return fmt::format(
      "pivot {:.3f} um / rotation {:.3f} urad from the target (tolerance {:.3f} um / {:.3f} urad)",
      1e6 * dt, 1e6 * rotationDistance(*seen.estimate, sp.target),
      1e6 * cfg.in_position_translation, 1e6 * cfg.in_position_rotation);
}

void Planner::Impl::startStop(bool then_disable, const std::string& why, std::uint64_t cmd) {
  owed.disable_after_stop = owed.disable_after_stop || then_disable;
  if (state == PlannerState::Stopping) return;
  const PoseSample from = state == PlannerState::Tracking ? trackingSample(now)
                          : sp.motion                     ? sp.motion->sample(now - sp.motion_t0)
                                                          : sp.current;
  try {
    sp.motion = makeStop(from, frame.pivot(), limits.motion);
  } catch (const std::exception& e) {
    // Cannot happen for a valid sample; if it does, the only safe thing left is to let go.
    enterFault(std::string("cannot plan a controlled stop: ") + e.what());
    return;
  }
  sp.motion_t0 = now;
  sp.target = sp.motion->goal().canonical();
  sp.target_user = frame.fromBase(sp.target);
  setState(PlannerState::Stopping, cmd,
           why + fmt::format(" (stop {:.3f} s)", sp.motion->duration()));
}

void Planner::Impl::finishStop() {
  holdAt(sp.motion ? sp.motion->goal() : sp.current.pose);
  endActive(owed.stop_end_result, owed.stop_end_reason);
  owed.stop_end_result = AckResult::Completed;
  owed.stop_end_reason.clear();
  const bool off = owed.disable_after_stop;
  owed.disable_after_stop = false;
  setState(off ? PlannerState::Disabled : PlannerState::EnabledIdle, 0,
           off ? "stopped, disabled" : "stopped");
  for (const auto& w : owed.stop_waiters) ack(w, AckResult::Completed);
  owed.stop_waiters.clear();
}

void Planner::Impl::enterFault(const std::string& fault) {
  if (std::find(faults.begin(), faults.end(), fault) == faults.end()) faults.push_back(fault);
  if (state == PlannerState::Fault) return;
  endActive(AckResult::Failed, "fault: " + fault);
  if (owed.settling.active()) ack(owed.settling, AckResult::Failed, "fault: " + fault);
  owed.settling = {};
  for (const auto& w : owed.stop_waiters) ack(w, AckResult::Failed, "fault: " + fault);
  owed.stop_waiters.clear();
  owed.disable_after_stop = false;
  sp.motion.reset();
  sp.current.velocity.setZero();
  sp.current.acceleration.setZero();
  setState(PlannerState::Fault, 0, fault);
}

// ---------------------------------------------------------------- the public face

Planner::Planner(const PlannerConfig& config)
    : config_(config), impl_(std::make_shared<Impl>(config)) {}

void Planner::command(const Command& c, double now) {
  impl_->command(c, now);
  // A new demand: a pending compensation switch starts its blend.
  if (impl_->comp && (c.kind == CommandKind::MoveAbsolute || c.kind == CommandKind::MoveRelative ||
                      c.kind == CommandKind::Home || c.kind == CommandKind::Track))
    impl_->comp->demand();
  state_ = impl_->state;
}

std::string Planner::track(const TrackSample& s, double now) {
  std::string r = impl_->track(s, now);
  if (r.empty() && impl_->comp) impl_->comp->demand();  // a sample of the stream: a demand
  state_ = impl_->state;
  return r;
}

void Planner::setCompensationEnabled(bool on) {
  if (impl_->comp) impl_->comp->setEnabled(on);
}

Pose Planner::Impl::compensate(const Pose& p, double sign) const {
  if (!comp) return p;
  const Vector6d& a = comp->applied();
  if (a.isZero(0)) return p;
  UserPose u = frame.fromBase(p);
  u.translation += sign * a.head<3>();
  u.rotation += sign * a.tail<3>();
  return frame.toBase(u);
}

SetpointOut Planner::step(const PlannerInputs& in) {
  SetpointOut out = impl_->step(in);
  state_ = impl_->state;
  return out;
}

Status Planner::status() const { return impl_->status(); }

std::vector<Ack> Planner::takeAcks() { return impl_->log.takeAcks(); }

std::vector<Event> Planner::takeEvents() { return impl_->log.takeEvents(); }

}  // namespace hexapod::tcs
