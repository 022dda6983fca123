// Planner: configuration checks and the names of states, commands and ack results.
#include "planner_impl.hpp"

#include <cmath>
#include <stdexcept>

namespace hexapod::tcs {

const char* toString(PlannerState s) {
  switch (s) {
    case PlannerState::Disabled:
      return "DISABLED";
    case PlannerState::EnabledIdle:
      return "ENABLED_IDLE";
    case PlannerState::Moving:
      return "MOVING";
    case PlannerState::Tracking:
      return "TRACKING";
    case PlannerState::Stopping:
      return "STOPPING";
    case PlannerState::Fault:
      return "FAULT";
  }
  return "UNKNOWN";
}

const char* toString(CommandKind k) {
  switch (k) {
    case CommandKind::Enable:
      return "ENABLE";
    case CommandKind::Disable:
      return "DISABLE";
    case CommandKind::MoveAbsolute:
      return "MOVE_ABSOLUTE";
    case CommandKind::MoveRelative:
      return "MOVE_RELATIVE";
    case CommandKind::Home:
      return "HOME";
    case CommandKind::Stop:
      return "STOP";
    case CommandKind::Abort:
      return "ABORT";
    case CommandKind::ClearFault:
      return "CLEAR_FAULT";
    case CommandKind::SetPivot:
      return "SET_PIVOT";
    case CommandKind::SetLimits:
      return "SET_LIMITS";
    case CommandKind::Track:
      return "TRACK";
    case CommandKind::SetCompensation:
      return "SET_COMPENSATION";
  }
  return "UNKNOWN";
}

const char* toString(AckResult r) {
  switch (r) {
    case AckResult::Accepted:
      return "ACCEPTED";
    case AckResult::InProgress:
      return "IN_PROGRESS";
    case AckResult::Completed:
      return "COMPLETED";
    case AckResult::Rejected:
      return "REJECTED";
    case AckResult::Failed:
      return "FAILED";
  }
  return "UNKNOWN";
}

std::string formatUser(const UserPose& u) {
  const double mm = 1e3, deg = 180.0 / M_PI;
  return fmt::format(
      "x {:.3f} mm y {:.3f} mm z {:.3f} mm rx {:.4f} deg ry {:.4f} deg rz {:.4f} deg",
      mm * u.translation.x(), mm * u.translation.y(), mm * u.translation.z(), deg * u.rotation.x(),
      deg * u.rotation.y(), deg * u.rotation.z());
}

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

void need(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("PlannerConfig." + field + ": " + what);
}

void checkLimits(const ActiveLimits& l, const std::string& name) {
  const std::pair<const char*, const trajectory::Limits*> sets[] = {
      {"translation", &l.motion.translation}, {"rotation", &l.motion.rotation}};
  for (const auto& [set, lim] : sets) {
    const std::string f = name + ".motion." + set;
    need(positive(lim->velocity), f + ".velocity", "must be finite and > 0");
    need(positive(lim->acceleration), f + ".acceleration", "must be finite and > 0");
    need(positive(lim->jerk), f + ".jerk", "must be finite and > 0");
  }
  for (int i = 0; i < 3; ++i)
    need(positive(l.workspace.translation_half_range(i)),
         name + ".workspace.translation_half_range", "every component must be finite and > 0");
  need(positive(l.workspace.max_rotation), name + ".workspace.max_rotation",
       "must be finite and > 0");
}

void checkWithin(const ActiveLimits& in, const ActiveLimits& hard, const std::string& name) {
  auto le = [&](double a, double b, const std::string& f) {
    need(a <= b * (1 + 1e-12), name + "." + f,
         fmt::format("{:g} exceeds the hard limit {:g}", a, b));
  };
  le(in.motion.translation.velocity, hard.motion.translation.velocity,
     "motion.translation.velocity");
  le(in.motion.translation.acceleration, hard.motion.translation.acceleration,
     "motion.translation.acceleration");
  le(in.motion.translation.jerk, hard.motion.translation.jerk, "motion.translation.jerk");
  le(in.motion.rotation.velocity, hard.motion.rotation.velocity, "motion.rotation.velocity");
  le(in.motion.rotation.acceleration, hard.motion.rotation.acceleration,
     "motion.rotation.acceleration");
  le(in.motion.rotation.jerk, hard.motion.rotation.jerk, "motion.rotation.jerk");
  for (int i = 0; i < 3; ++i)
    le(in.workspace.translation_half_range(i), hard.workspace.translation_half_range(i),
       std::string("workspace.translation_half_range.") + "xyz"[i]);
  le(in.workspace.max_rotation, hard.workspace.max_rotation, "workspace.max_rotation");
}

}  // namespace

void validateConfig(const PlannerConfig& c) {
  checkLimits(c.hard_limits, "hard_limits");
  checkLimits(c.initial_limits, "initial_limits");
  checkWithin(c.initial_limits, c.hard_limits, "initial_limits");
  // The hard workspace may not exceed the geometry's: the forward kinematics and the design
  // checks are only valid there.
  const auto& g = c.geometry.workspace;
  for (int i = 0; i < 3; ++i)
    need(c.hard_limits.workspace.translation_half_range(i) <= g.translation_half_range(i) + 1e-12,
         std::string("hard_limits.workspace.translation_half_range.") + "xyz"[i],
         fmt::format("{:g} m exceeds the geometry's workspace {:g} m",
                     c.hard_limits.workspace.translation_half_range(i),
                     g.translation_half_range(i)));
  need(c.hard_limits.workspace.max_rotation <= g.max_rotation + 1e-12,
       "hard_limits.workspace.max_rotation",
       fmt::format("{:g} rad exceeds the geometry's workspace {:g} rad",
                   c.hard_limits.workspace.max_rotation, g.max_rotation));
  need(std::isfinite(c.max_sensor_condition) && c.max_sensor_condition >= 1, "max_sensor_condition",
       "must be finite and >= 1");
  need(positive(c.in_position_translation), "in_position_translation", "must be finite and > 0");
  need(positive(c.in_position_rotation), "in_position_rotation", "must be finite and > 0");
  need(positive(c.estimate_timeout), "estimate_timeout", "must be finite and > 0");
  need(positive(c.lost_tracker_age), "lost_tracker_age", "must be finite and > 0");
  need(positive(c.settle_timeout), "settle_timeout", "must be finite and > 0");
  need(std::isfinite(c.controller_grace) && c.controller_grace >= 0, "controller_grace",
       "must be finite and >= 0");
  const auto& t = c.tracking;
  need(std::isfinite(t.max_extrapolation) && t.max_extrapolation >= 0, "tracking.max_extrapolation",
       "must be finite and >= 0");
  need(positive(t.timeout), "tracking.timeout", "must be finite and > 0");
  need(t.max_extrapolation <= t.timeout, "tracking.max_extrapolation",
       "must not exceed tracking.timeout");
  need(positive(t.max_lead), "tracking.max_lead", "must be finite and > 0");
  need(t.max_samples >= 4, "tracking.max_samples", "must be >= 4");
  need(c.on_new_move == OnNewMove::Blend || c.on_new_move == OnNewMove::Reject, "on_new_move",
       "unknown value");
}

}  // namespace hexapod::tcs
