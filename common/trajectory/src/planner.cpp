// Planner: commands, states and acknowledgements. A command is validated completely before
// anything changes, so a rejected command leaves the planner exactly as it was.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

constexpr std::size_t kRecentIds = 256;
constexpr double kMaxPivot = 10.0;  // m from the platform origin: anything further is a typo

PoseSample restAt(const Pose& p) {
  PoseSample s;
  s.pose = p;
  s.s = 1;
  s.done = true;
  return s;
}

}  // namespace

Planner::Impl::Impl(const PlannerConfig& c)
    : cfg((validateConfig(c), c)),
      checker(c.geometry, c.max_sensor_condition),
      frame(c.geometry.home, c.geometry.pivot),
      limits(c.initial_limits),
      stream(c.tracking) {
  holdAt(c.geometry.home);
}

// ---------------------------------------------------------------- states and acks

bool Planner::Impl::enabled() const {
  return state != PlannerState::Disabled && state != PlannerState::Fault;
}

bool Planner::Impl::moving() const {
  return state == PlannerState::Moving || state == PlannerState::Tracking || state == PlannerState::Stopping;
}

void Planner::Impl::ack(const CommandRef& r, AckResult res, const std::string& reason) {
  acks.push_back(Ack{r.id, r.sender, res, reason});
}

void Planner::Impl::reject(const Command& c, const std::string& reason) {
  acks.push_back(Ack{c.id, c.sender, AckResult::Rejected,
                     std::string(toString(c.kind)) + " rejected: " + reason});
}

void Planner::Impl::setState(PlannerState to, std::uint64_t cmd, const std::string& text) {
  if (to == state) return;
  events.push_back(Event{state, to, cmd, text, now});
  state = to;
}

void Planner::Impl::holdAt(const Pose& p) {
  target = p.canonical();
  target_user = frame.fromBase(target);
  current = restAt(target);
  motion.reset();
}

void Planner::Impl::endActive(AckResult res, const std::string& reason) {
  if (!active.active()) return;
  ack(active, res, reason);
  active = {};
}

void Planner::Impl::endSettling(const std::string& superseded_by) {
  if (!settling.active()) return;
  if (inPosition()) ack(settling, AckResult::Completed);
  else ack(settling, AckResult::Failed, "not in position when " + superseded_by + ": " + positionError());
  settling = {};
}

bool Planner::Impl::inPosition() const {
  if (!estimate || !enabled() || moving()) return false;
  const double dt = (estimate->toBase(frame.pivot()) - target.toBase(frame.pivot())).norm();
  return dt <= cfg.in_position_translation && rotationDistance(*estimate, target) <= cfg.in_position_rotation;
}

std::string Planner::Impl::positionError() const {
  if (!estimate) return "no valid pose estimate";
  const double dt = (estimate->toBase(frame.pivot()) - target.toBase(frame.pivot())).norm();
  return fmt("pivot %.3f um / rotation %.3f urad from the target (tolerance %.3f um / %.3f urad)", 1e6 * dt,
             1e6 * rotationDistance(*estimate, target), 1e6 * cfg.in_position_translation,
             1e6 * cfg.in_position_rotation);
}

void Planner::Impl::startStop(bool then_disable, const std::string& why, std::uint64_t cmd) {
  disable_after_stop = disable_after_stop || then_disable;
  if (state == PlannerState::Stopping) return;
  const PoseSample from =
      state == PlannerState::Tracking ? trackingSample(now) : motion ? motion->sample(now - motion_t0) : current;
  try {
    motion = makeStop(from, frame.pivot(), limits.motion);
  } catch (const std::exception& e) {
    // Cannot happen for a valid sample; if it does, the only safe thing left is to let go.
    enterFault(std::string("cannot plan a controlled stop: ") + e.what());
    return;
  }
  motion_t0 = now;
  target = motion->goal().canonical();
  target_user = frame.fromBase(target);
  setState(PlannerState::Stopping, cmd, why + fmt(" (stop %.3f s)", motion->duration()));
}

void Planner::Impl::finishStop() {
  holdAt(motion ? motion->goal() : current.pose);
  endActive(stop_end_result, stop_end_reason);
  stop_end_result = AckResult::Completed;
  stop_end_reason.clear();
  const bool off = disable_after_stop;
  disable_after_stop = false;
  setState(off ? PlannerState::Disabled : PlannerState::EnabledIdle, 0, off ? "stopped, disabled" : "stopped");
  for (const auto& w : stop_waiters) ack(w, AckResult::Completed);
  stop_waiters.clear();
}

void Planner::Impl::enterFault(const std::string& fault) {
  if (std::find(faults.begin(), faults.end(), fault) == faults.end()) faults.push_back(fault);
  if (state == PlannerState::Fault) return;
  endActive(AckResult::Failed, "fault: " + fault);
  if (settling.active()) ack(settling, AckResult::Failed, "fault: " + fault);
  settling = {};
  for (const auto& w : stop_waiters) ack(w, AckResult::Failed, "fault: " + fault);
  stop_waiters.clear();
  disable_after_stop = false;
  motion.reset();
  current.velocity.setZero();
  current.acceleration.setZero();
  setState(PlannerState::Fault, 0, fault);
}

// ---------------------------------------------------------------- commands

void Planner::Impl::command(const Command& c, double t) {
  if (std::isfinite(t)) now = std::max(now, t);
  if (c.id == 0) return reject(c, "command_id 0 is invalid (must be > 0)");
  if (c.sender.empty()) return reject(c, "sender is empty (name the sender)");
  const auto key = std::make_pair(c.sender, c.id);
  if (std::find(recent_ids.begin(), recent_ids.end(), key) != recent_ids.end())
    return reject(c, fmt("duplicate command_id %llu from this sender", static_cast<unsigned long long>(c.id)));
  recent_ids.push_back(key);
  if (recent_ids.size() > kRecentIds) recent_ids.pop_front();
  if (!std::isfinite(c.valid_until)) return reject(c, "malformed: valid_until is not finite");
  if (c.valid_until > 0 && c.valid_until < now)
    return reject(c, fmt("too late: valid until %.3f s, received at %.3f s (%.3f s late)", c.valid_until, now,
                         now - c.valid_until));
  switch (c.kind) {
    case CommandKind::Enable: return enable(c);
    case CommandKind::Disable: return disable(c);
    case CommandKind::MoveAbsolute:
    case CommandKind::MoveRelative:
    case CommandKind::Home: return move(c);
    case CommandKind::Stop: return stop(c);
    case CommandKind::Abort: return abort(c);
    case CommandKind::ClearFault: return clearFault(c);
    case CommandKind::SetPivot: return setPivot(c);
    case CommandKind::SetLimits: return setLimits(c);
    case CommandKind::Track: return startTrack(c);
  }
  acks.push_back(Ack{c.id, c.sender, AckResult::Rejected,
                     fmt("unknown command kind %d", static_cast<int>(c.kind))});
}

void Planner::Impl::enable(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (state == PlannerState::Fault)
    return reject(c, "in FAULT (" + (faults.empty() ? std::string("?") : faults.front()) +
                         "): send CLEAR_FAULT first");
  if (enabled()) return ack(r, AckResult::Completed);  // already enabled: nothing to do
  if (!estimate) return reject(c, "no valid pose estimate: cannot enable (check state_estimator)");
  holdAt(*estimate);  // the setpoint starts where the platform is: no jump
  enabled_at = last_estimate_time = now;
  setState(PlannerState::EnabledIdle, c.id, "enabled by " + c.sender);
  ack(r, AckResult::Completed);
}

void Planner::Impl::disable(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (state == PlannerState::Fault) return reject(c, "in FAULT: already in the safe state; send CLEAR_FAULT");
  if (state == PlannerState::Disabled) return ack(r, AckResult::Completed);
  if (state == PlannerState::EnabledIdle) {
    endSettling("disabled");
    setState(PlannerState::Disabled, c.id, "disabled by " + c.sender);
    return ack(r, AckResult::Completed);
  }
  // Moving: a controlled stop first, then the safe state.
  if (state != PlannerState::Stopping)
    endActive(AckResult::Failed, fmt("disabled by command %llu from %s", static_cast<unsigned long long>(c.id),
                                     c.sender.c_str()));
  ack(r, AckResult::Accepted);
  stop_waiters.push_back(r);
  startStop(true, "stopping to disable (" + c.sender + ")", c.id);
}

void Planner::Impl::stop(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  if (!moving()) return ack(r, AckResult::Completed);  // nothing moves
  if (state != PlannerState::Stopping)
    endActive(AckResult::Failed, fmt("stopped by command %llu from %s", static_cast<unsigned long long>(c.id),
                                     c.sender.c_str()));
  ack(r, AckResult::Accepted);
  stop_waiters.push_back(r);
  startStop(false, "stop by " + c.sender, c.id);
}

void Planner::Impl::abort(const Command& c) {
  const CommandRef r{c.id, c.sender, c.kind};
  const std::string why =
      fmt("aborted by command %llu from %s", static_cast<unsigned long long>(c.id), c.sender.c_str());
  endActive(AckResult::Failed, why);
  if (settling.active()) ack(settling, AckResult::Failed, why);
  settling = {};
  for (const auto& w : stop_waiters)
    ack(w, w.kind == CommandKind::Disable ? AckResult::Completed : AckResult::Failed, why);
  stop_waiters.clear();
  disable_after_stop = false;
  if (motion || state == PlannerState::Tracking) holdAt(current.pose);  // what the setpoint was, at rest
  motion.reset();
  if (state != PlannerState::Fault) setState(PlannerState::Disabled, c.id, why);
  ack(r, AckResult::Completed);
}

void Planner::Impl::clearFault(const Command& c) {
  if (state != PlannerState::Fault) return reject(c, std::string("not in FAULT (state ") + toString(state) + "): nothing to clear");
  if (!estimate) return reject(c, "the cause is still present: no valid pose estimate (check state_estimator)");
  faults.clear();
  setState(PlannerState::Disabled, c.id, "fault cleared by " + c.sender);
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::move(const Command& c) {
  if (state == PlannerState::Disabled) return reject(c, "not enabled (state DISABLED): send ENABLE first");
  if (state == PlannerState::Fault) return reject(c, "in FAULT: send CLEAR_FAULT, then ENABLE");
  if (state == PlannerState::Tracking)
    return reject(c, fmt("tracking stream %llu: send STOP first", static_cast<unsigned long long>(track_id)));
  if (state == PlannerState::Stopping) return reject(c, "stopping: wait until the stop ends");
  if (state == PlannerState::Moving && cfg.on_new_move == OnNewMove::Reject)
    return reject(c, fmt("busy: move %llu from %s in progress (on_new_move REJECT): wait for it or send STOP",
                         static_cast<unsigned long long>(active.id), active.sender.c_str()));
  if (c.kind != CommandKind::Home && !c.target.finite())
    return reject(c, "malformed target: translation or rotation is not finite");
  UserPose goal_u;  // HOME: the user-frame origin
  if (c.kind == CommandKind::MoveAbsolute) goal_u = c.target;
  if (c.kind == CommandKind::MoveRelative) goal_u = frame.offset(target_user, c.target);
  // Angles beyond a turn are a typo, not a pose (and would wrap silently).
  if (goal_u.translation.cwiseAbs().maxCoeff() > 1e3 || goal_u.rotation.cwiseAbs().maxCoeff() > 2 * M_PI)
    return reject(c, "target " + formatUser(goal_u) + " is outside the workspace (absurd value)");
  const Pose goal = frame.toBase(goal_u);
  if (const auto v = checker.checkPose(goal, frame, limits.workspace))
    return reject(c, "target " + formatUser(goal_u) + ": " + v->limit);
  std::shared_ptr<const Motion> m;
  try {
    if (state == PlannerState::Moving) m = makeBlend(motion, now - motion_t0, goal, frame.pivot(), limits.motion);
    else m = makeMove(current.pose, goal, frame.pivot(), limits.motion);
  } catch (const std::exception& e) {
    return reject(c, std::string("cannot plan the move: ") + e.what());
  }
  if (const auto v = checker.checkMotion(*m, frame, limits.workspace)) return reject(c, v->describe());

  const std::string by = fmt("command %llu from %s", static_cast<unsigned long long>(c.id), c.sender.c_str());
  endActive(AckResult::Failed, "superseded by " + by + " (blended into it)");
  endSettling("superseded by " + by);
  motion = m;
  motion_t0 = now;
  target = goal;
  target_user = goal_u;
  active = CommandRef{c.id, c.sender, c.kind};
  ack(active, AckResult::Accepted);
  setState(PlannerState::Moving, c.id, fmt("move %llu (%.3f s)", static_cast<unsigned long long>(c.id), m->duration()));
}

void Planner::Impl::setPivot(const Command& c) {
  if (moving()) return reject(c, std::string("not while moving (state ") + toString(state) + ")");
  if (!c.pivot.allFinite()) return reject(c, "malformed pivot: not finite");
  if (c.pivot.norm() > kMaxPivot)
    return reject(c, fmt("pivot %.3f m from the platform origin exceeds %.0f m", c.pivot.norm(), kMaxPivot));
  const UserFrame next(frame.home(), c.pivot);
  if (enabled())
    if (const auto v = checker.checkPose(target, next, limits.workspace))
      return reject(c, "with this pivot the current pose " + formatUser(next.fromBase(target)) +
                           " lies outside the workspace: " + v->limit);
  frame = next;
  target_user = frame.fromBase(target);
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::setLimits(const Command& c) {
  if (moving()) return reject(c, std::string("not while moving (state ") + toString(state) + ")");
  ActiveLimits next = limits;
  const ActiveLimits& hard = cfg.hard_limits;
  std::string bad;
  auto field = [&](double v, double hard_v, double& out, const char* name, const char* unit) {
    if (!bad.empty()) return;
    if (!std::isfinite(v)) bad = fmt("malformed: %s is not finite", name);
    else if (v > hard_v * (1 + 1e-12)) bad = fmt("%s %g %s exceeds the hard limit %g %s", name, v, unit, hard_v, unit);
    else if (v > 0) out = v;  // <= 0 keeps the active value
  };
  const auto &in = c.limits.motion, &h = hard.motion;
  field(in.translation.velocity, h.translation.velocity, next.motion.translation.velocity, "translation velocity", "m/s");
  field(in.translation.acceleration, h.translation.acceleration, next.motion.translation.acceleration,
        "translation acceleration", "m/s^2");
  field(in.translation.jerk, h.translation.jerk, next.motion.translation.jerk, "translation jerk", "m/s^3");
  field(in.rotation.velocity, h.rotation.velocity, next.motion.rotation.velocity, "rotation velocity", "rad/s");
  field(in.rotation.acceleration, h.rotation.acceleration, next.motion.rotation.acceleration, "rotation acceleration",
        "rad/s^2");
  field(in.rotation.jerk, h.rotation.jerk, next.motion.rotation.jerk, "rotation jerk", "rad/s^3");
  const char* axes[] = {"workspace x half range", "workspace y half range", "workspace z half range"};
  for (int i = 0; i < 3; ++i)
    field(c.limits.workspace.translation_half_range(i), hard.workspace.translation_half_range(i),
          next.workspace.translation_half_range(i), axes[i], "m");
  field(c.limits.workspace.max_rotation, hard.workspace.max_rotation, next.workspace.max_rotation,
        "workspace rotation", "rad");
  if (!bad.empty()) return reject(c, bad);
  if (enabled())
    if (const auto v = checker.checkPose(target, frame, next.workspace))
      return reject(c, "the current pose " + formatUser(target_user) + " lies outside the new workspace: " + v->limit);
  limits = next;
  ack(CommandRef{c.id, c.sender, c.kind}, AckResult::Completed);
}

void Planner::Impl::startTrack(const Command& c) {
  if (state == PlannerState::Disabled) return reject(c, "not enabled (state DISABLED): send ENABLE first");
  if (state == PlannerState::Fault) return reject(c, "in FAULT: send CLEAR_FAULT, then ENABLE");
  if (state == PlannerState::Tracking)
    return reject(c, fmt("already tracking stream %llu: send STOP first", static_cast<unsigned long long>(track_id)));
  if (state == PlannerState::Moving)
    return reject(c, fmt("move %llu in progress: wait for it or send STOP", static_cast<unsigned long long>(active.id)));
  if (state == PlannerState::Stopping) return reject(c, "stopping: wait until the stop ends");
  if (c.track_id == 0) return reject(c, "track_id 0 is invalid (must be > 0)");
  endSettling(fmt("tracking started (command %llu)", static_cast<unsigned long long>(c.id)));
  stream = TrackInterpolator(cfg.tracking);
  track_id = c.track_id;
  phase = TrackPhase::Waiting;
  track_start = now;
  active = CommandRef{c.id, c.sender, c.kind};
  ack(active, AckResult::Accepted);
  setState(PlannerState::Tracking, c.id, fmt("tracking stream %llu", static_cast<unsigned long long>(track_id)));
  // Samples that arrived before the command (another topic, no ordering between them).
  std::deque<TrackSample> early_samples;
  early_samples.swap(early);
  for (const auto& s : early_samples)
    if (s.track_id == track_id && state == PlannerState::Tracking) pushSample(s, now);
}

// ---------------------------------------------------------------- the public face

Planner::Planner(const PlannerConfig& config) : config_(config), impl_(std::make_shared<Impl>(config)) {}

void Planner::command(const Command& c, double now) {
  impl_->command(c, now);
  state_ = impl_->state;
}

std::string Planner::track(const TrackSample& s, double now) {
  std::string r = impl_->track(s, now);
  state_ = impl_->state;
  return r;
}

SetpointOut Planner::step(const PlannerInputs& in) {
  const SetpointOut out = impl_->step(in);
  state_ = impl_->state;
  return out;
}

Status Planner::status() const { return impl_->status(); }

std::vector<Ack> Planner::takeAcks() {
  std::vector<Ack> out;
  out.swap(impl_->acks);
  return out;
}

std::vector<Event> Planner::takeEvents() {
  std::vector<Event> out;
  out.swap(impl_->events);
  return out;
}

}  // namespace hexapod::trajectory
