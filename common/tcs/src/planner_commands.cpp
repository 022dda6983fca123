// Planner: one handler per command kind. A command is validated completely before anything
// changes, so a rejected command leaves the planner exactly as it was.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace hexapod::tcs {

namespace {

constexpr double kMaxPivot = 10.0;  // m from the platform origin: anything further is a typo

}  // namespace

void Planner::Impl::command(const Command& c, double t) {
  if (std::isfinite(t)) now = std::max(now, t);
  if (const std::string why = log.admit(c, now); !why.empty()) return reject(c, why);
  switch (c.kind) {
    case CommandKind::Enable:
      return enable(c);
    case CommandKind::Disable:
      return disable(c);
    case CommandKind::MoveAbsolute:
    case CommandKind::MoveRelative:
    case CommandKind::Home:
      return move(c);
    case CommandKind::Stop:
      return stop(c);
    case CommandKind::Abort:
      return abort(c);
    case CommandKind::ClearFault:
      return clearFault(c);
    case CommandKind::SetPivot:
      return setPivot(c);
    case CommandKind::SetLimits:
      return setLimits(c);
    case CommandKind::Track:
      return startTrack(c);
    case CommandKind::SetCompensation:
      if (!comp)
        return reject(c, "no look-up compensation configured (trajectory_planner `compensation`)");
      comp->setEnabled(c.compensation_on);
      return ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
  }
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Rejected,
      fmt::format("unknown command kind {}", static_cast<int>(c.kind)));
}

void Planner::Impl::enable(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (state == PlannerState::Fault)
    return reject(c, "in FAULT (" + (faults.empty() ? std::string("?") : faults.front()) +
                         "): send CLEAR_FAULT first");
  if (enabled()) return ack(r, AckResult::Completed);  // already enabled: nothing to do
  if (!seen.estimate)
    return reject(c, "no valid pose estimate: cannot enable (check state_estimator)");
  holdAt(*seen.estimate);  // the setpoint starts where the platform is: no jump
  seen.enabled_at = seen.last_estimate_time = now;
  setState(PlannerState::EnabledIdle, c.id, "enabled by " + c.sender);
  ack(r, AckResult::Completed);
}

void Planner::Impl::acceptStop(const CommandRef& r) {
  // The stop is planned first so the ack can say how long it takes; a stop that could not be
  // planned has already failed its waiters (FAULT), and a second ack would contradict that.
  if (state != PlannerState::Stopping || !sp.motion) return;
  log.accept(r, planOf(*sp.motion, now - sp.motion_t0));
}

void Planner::Impl::disable(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (state == PlannerState::Fault)
    return reject(c, "in FAULT: already in the safe state; send CLEAR_FAULT");
  if (state == PlannerState::Disabled) return ack(r, AckResult::Completed);
  if (state == PlannerState::EnabledIdle) {
    endSettling("disabled");
    setState(PlannerState::Disabled, c.id, "disabled by " + c.sender);
    return ack(r, AckResult::Completed);
  }
  // Moving: a controlled stop first, then the safe state.
  if (state != PlannerState::Stopping)
    endActive(AckResult::Failed, fmt::format("disabled by command {} from {}", c.id, c.sender));
  owed.stop_waiters.push_back(r);
  startStop(true, "stopping to disable (" + c.sender + ")", c.id);
  acceptStop(r);
}

void Planner::Impl::stop(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (!moving()) return ack(r, AckResult::Completed);  // nothing moves
  if (state != PlannerState::Stopping)
    endActive(AckResult::Failed, fmt::format("stopped by command {} from {}", c.id, c.sender));
  owed.stop_waiters.push_back(r);
  startStop(false, "stop by " + c.sender, c.id);
  acceptStop(r);
}

void Planner::Impl::abort(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  const std::string why = fmt::format("aborted by command {} from {}", c.id, c.sender);
  endActive(AckResult::Failed, why);
  if (owed.settling.active()) ack(owed.settling, AckResult::Failed, why);
  owed.settling = {};
  for (const auto& w : owed.stop_waiters)
    ack(w, w.kind == CommandKind::Disable ? AckResult::Completed : AckResult::Failed, why);
  owed.stop_waiters.clear();
  owed.disable_after_stop = false;
  if (sp.motion || state == PlannerState::Tracking)
    holdAt(sp.current.pose);  // what the setpoint was, at rest
  sp.motion.reset();
  if (state != PlannerState::Fault) setState(PlannerState::Disabled, c.id, why);
  ack(r, AckResult::Completed);
}

void Planner::Impl::clearFault(const Command& c) {
  if (state != PlannerState::Fault)
    return reject(c, std::string("not in FAULT (state ") + toString(state) + "): nothing to clear");
  if (!seen.estimate)
    return reject(c, "the cause is still present: no valid pose estimate (check state_estimator)");
  faults.clear();
  setState(PlannerState::Disabled, c.id, "fault cleared by " + c.sender);
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::move(const Command& c) {
  if (state == PlannerState::Disabled)
    return reject(c, "not enabled (state DISABLED): send ENABLE first");
  if (state == PlannerState::Fault) return reject(c, "in FAULT: send CLEAR_FAULT, then ENABLE");
  if (state == PlannerState::Tracking)
    return reject(c, fmt::format("tracking stream {}: send STOP first", tracking.id));
  if (state == PlannerState::Stopping) return reject(c, "stopping: wait until the stop ends");
  if (state == PlannerState::Moving && cfg.on_new_move == OnNewMove::Reject)
    return reject(
        c, fmt::format(
               "busy: move {} from {} in progress (on_new_move REJECT): wait for it or send STOP",
               owed.active.id, owed.active.sender));
  if (c.kind != CommandKind::Home && !c.target.finite())
    return reject(c, "malformed target: translation or rotation is not finite");
  UserPose goal_u;  // HOME: the user-frame origin
  if (c.kind == CommandKind::MoveAbsolute) goal_u = c.target;
  if (c.kind == CommandKind::MoveRelative) goal_u = frame.offset(sp.target_user, c.target);
  // Angles beyond a turn are a typo, not a pose (and would wrap silently).
  if (goal_u.translation.cwiseAbs().maxCoeff() > 1e3 ||
      goal_u.rotation.cwiseAbs().maxCoeff() > 2 * M_PI)
    return reject(c, "target " + formatUser(goal_u) + " is outside the workspace (absurd value)");
  const Pose goal = frame.toBase(goal_u);
  if (const auto v = checker.checkPose(goal, frame, limits.workspace))
    return reject(c, "target " + formatUser(goal_u) + ": " + v->limit);
  std::shared_ptr<const Motion> m;
  try {
    if (state == PlannerState::Moving)
      m = makeBlend(sp.motion, now - sp.motion_t0, goal, frame.pivot(), limits.motion);
    else
      m = makeMove(sp.current.pose, goal, frame.pivot(), limits.motion);
  } catch (const std::exception& e) {
    return reject(c, std::string("cannot plan the move: ") + e.what());
  }
  if (const auto v = checker.checkMotion(*m, frame, limits.workspace))
    return reject(c, v->describe());

  const std::string by = fmt::format("command {} from {}", c.id, c.sender);
  endActive(AckResult::Failed, "superseded by " + by + " (blended into it)");
  endSettling("superseded by " + by);
  sp.motion = m;
  sp.motion_t0 = now;
  sp.target = goal;
  sp.target_user = goal_u;
  owed.active = CommandRef{c.id, c.sender, c.kind};
  log.accept(owed.active, planOf(*m, 0));
  setState(PlannerState::Moving, c.id, fmt::format("move {} ({:.3f} s)", c.id, m->duration()));
}

void Planner::Impl::setPivot(const Command& c) {
  if (moving()) return reject(c, std::string("not while moving (state ") + toString(state) + ")");
  if (!c.pivot.allFinite()) return reject(c, "malformed pivot: not finite");
  if (c.pivot.norm() > kMaxPivot)
    return reject(c, fmt::format("pivot {:.3f} m from the platform origin exceeds {:.0f} m",
                                 c.pivot.norm(), kMaxPivot));
  const UserFrame next(frame.home(), c.pivot);
  if (enabled())
    if (const auto v = checker.checkPose(sp.target, next, limits.workspace))
      return reject(c, "with this pivot the current pose " + formatUser(next.fromBase(sp.target)) +
                           " lies outside the workspace: " + v->limit);
  frame = next;
  sp.target_user = frame.fromBase(sp.target);
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::setLimits(const Command& c) {
  if (moving()) return reject(c, std::string("not while moving (state ") + toString(state) + ")");
  ActiveLimits next = limits;
  const ActiveLimits& hard = cfg.hard_limits;
  std::string bad;
  auto field = [&](double v, double hard_v, double& out, const char* name, const char* unit) {
    if (!bad.empty()) return;
    if (!std::isfinite(v))
      bad = fmt::format("malformed: {} is not finite", name);
    else if (v > hard_v * (1 + 1e-12))
      bad = fmt::format("{} {:g} {} exceeds the hard limit {:g} {}", name, v, unit, hard_v, unit);
    else if (v > 0)
      out = v;  // <= 0 keeps the active value
  };
  const auto &in = c.limits.motion, &h = hard.motion;
  field(in.translation.velocity, h.translation.velocity, next.motion.translation.velocity,
        "translation velocity", "m/s");
  field(in.translation.acceleration, h.translation.acceleration,
        next.motion.translation.acceleration, "translation acceleration", "m/s^2");
  field(in.translation.jerk, h.translation.jerk, next.motion.translation.jerk, "translation jerk",
        "m/s^3");
  field(in.rotation.velocity, h.rotation.velocity, next.motion.rotation.velocity,
        "rotation velocity", "rad/s");
  field(in.rotation.acceleration, h.rotation.acceleration, next.motion.rotation.acceleration,
        "rotation acceleration", "rad/s^2");
  field(in.rotation.jerk, h.rotation.jerk, next.motion.rotation.jerk, "rotation jerk", "rad/s^3");
  const char* axes[] = {"workspace x half range", "workspace y half range",
                        "workspace z half range"};
  for (int i = 0; i < 3; ++i)
    field(c.limits.workspace.translation_half_range(i), hard.workspace.translation_half_range(i),
          next.workspace.translation_half_range(i), axes[i], "m");
  field(c.limits.workspace.max_rotation, hard.workspace.max_rotation, next.workspace.max_rotation,
        "workspace rotation", "rad");
  if (!bad.empty()) return reject(c, bad);
  if (enabled())
    if (const auto v = checker.checkPose(sp.target, frame, next.workspace))
      return reject(c, "the current pose " + formatUser(sp.target_user) +
                           " lies outside the new workspace: " + v->limit);
  limits = next;
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::startTrack(const Command& c) {
  if (state == PlannerState::Disabled)
    return reject(c, "not enabled (state DISABLED): send ENABLE first");
  if (state == PlannerState::Fault) return reject(c, "in FAULT: send CLEAR_FAULT, then ENABLE");
  if (state == PlannerState::Tracking)
    return reject(c, fmt::format("already tracking stream {}: send STOP first", tracking.id));
  if (state == PlannerState::Moving)
    return reject(c, fmt::format("move {} in progress: wait for it or send STOP", owed.active.id));
  if (state == PlannerState::Stopping) return reject(c, "stopping: wait until the stop ends");
  if (c.track_id == 0) return reject(c, "track_id 0 is invalid (must be > 0)");
  endSettling(fmt::format("tracking started (command {})", c.id));
  tracking.stream = TrackInterpolator(cfg.tracking);
  tracking.id = c.track_id;
  tracking.phase = TrackState::Phase::Waiting;
  tracking.start = now;
  owed.active = CommandRef{c.id, c.sender, c.kind};
  log.accept(owed.active, MotionPlan{});  // open-ended: the stream decides
  setState(PlannerState::Tracking, c.id, fmt::format("tracking stream {}", tracking.id));
  // Samples that arrived before the command (another topic, no ordering between them).
  std::deque<TrackSample> early_samples;
  early_samples.swap(tracking.early);
  for (const auto& s : early_samples)
    if (s.track_id == tracking.id && state == PlannerState::Tracking) pushSample(s, now);
}

}  // namespace hexapod::tcs
