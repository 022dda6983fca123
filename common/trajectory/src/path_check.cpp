// The workspace check of a pose and of a whole motion (docs/trajectory.md, "Path check").
#include "hexapod/trajectory/path_check.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

constexpr double kDeg = M_PI / 180;
// Largest step between checked poses: no limit the design model knows changes by more than a
// small fraction of its margin over 1 mm of pivot travel or 1 mrad of rotation.
constexpr double kMaxStepTranslation = 1e-3;  // m
constexpr double kMaxStepRotation = 1e-3;     // rad

std::string userText(const UserPose& u) {
  return fmt::format(
      "x {:.3f} mm y {:.3f} mm z {:.3f} mm rx {:.4f} deg ry {:.4f} deg rz {:.4f} deg",
      u.translation.x() * 1e3, u.translation.y() * 1e3, u.translation.z() * 1e3,
      u.rotation.x() / kDeg, u.rotation.y() / kDeg, u.rotation.z() / kDeg);
}

// The value and its bound, so an operator sees by how much and in which direction; at a
// crossing found by bisection the value is the bound, and the text says so.
std::string violationText(const design::Violation& v) {
  const std::string who = v.set + " " + std::to_string(v.leg);
  const bool at_bound = std::abs(v.value - v.bound) < 1e-6;  // m or rad
  auto text = [&](const char* what, const char* over, const char* unit, double scale, int digits) {
    const std::string b = fmt::format("{:.{}f} {}", v.bound * scale, digits, unit);
    if (at_bound)
      return who + " " + what + " reaches its " +
             (v.kind == design::LimitKind::StrokeMin ? "min " : "max ") + b;
    return fmt::format("{} {} {:.{}f} {} {} {}", who, what, v.value * scale, digits, unit, over, b);
  };
  switch (v.kind) {
    case design::LimitKind::StrokeMin:
      return text("length", "below its min", "m", 1, 4);
    case design::LimitKind::StrokeMax:
      return text("length", "above its max", "m", 1, 4);
    case design::LimitKind::BaseJointAngle:
      return text("base joint angle", "above its max", "deg", 1 / kDeg, 2);
    case design::LimitKind::PlatformJointAngle:
      return text("platform joint angle", "above its max", "deg", 1 / kDeg, 2);
    case design::LimitKind::Clearance:
      return who + " clearance to " + v.other_set + " " + std::to_string(v.other_leg) +
             fmt::format(" {:.1f} mm, below the legs' radii {:.1f} mm", v.value * 1e3,
                         v.bound * 1e3);
  }
  return who + " " + v.describe();
}

bool validPose(const Pose& p) {
  return p.position.allFinite() && p.rotation.coeffs().allFinite() &&
         std::abs(p.rotation.norm() - 1) < 1e-6;
}

}  // namespace

std::string PathViolation::describe() const {
  if (!on_path) return "outside the workspace at " + userText(where) + ": " + limit;
  return "outside the workspace at " +
         fmt::format("{:.0f} % of the path (t = {:.3f} s, ", fraction * 100, time) +
         userText(where) + "): " + limit;
}

PathChecker::PathChecker(const HexapodGeometry& geometry, double max_sensor_condition)
    : feasibility_(designModelOf(geometry)),
      sensors_(geometry.sensors),
      max_condition_(max_sensor_condition) {
  // +inf is allowed: no conditioning check (a test rig without an accuracy requirement).
  if (!(max_sensor_condition >= 1))
    throw std::invalid_argument("PathChecker: max_sensor_condition must be >= 1 (got " +
                                fmt::format("{:g}", max_sensor_condition) + ")");
}

std::optional<PathViolation> PathChecker::checkPose(const Pose& pose, const UserFrame& frame,
                                                    const WorkspaceLimits& ws) const {
  PathViolation out;
  auto violation = [&](std::string limit) {
    out.limit = std::move(limit);
    return std::optional<PathViolation>(out);
  };
  if (!validPose(pose))
    return violation("the pose is not finite (or its quaternion not a unit one)");
  out.where = frame.fromBase(pose);
  if (!ws.translation_half_range.allFinite() || !(ws.translation_half_range.minCoeff() > 0) ||
      !std::isfinite(ws.max_rotation) || !(ws.max_rotation > 0))
    return violation("the workspace limits are not set (half ranges and max rotation must be > 0)");
  static const char* const axis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double t = out.where.translation(i);
    if (std::abs(t) > ws.translation_half_range(i))
      return violation(std::string("workspace: pivot ") + axis[i] +
                       fmt::format(" {:.3f} mm outside +-{:.3f} mm", t * 1e3,
                                   ws.translation_half_range(i) * 1e3));
  }
  // The rotation from home about the pivot, whatever its axis.
  const double angle = rotationDistance(pose, frame.home());
  if (angle > ws.max_rotation)
    return violation(
        fmt::format("workspace: rotation {:.4f} deg from home above its max {:.4f} deg",
                    angle / kDeg, ws.max_rotation / kDeg));
  if (const auto v = feasibility_.check(pose)) return violation(violationText(*v));
  if (std::isfinite(max_condition_)) {
    // The estimator's pose error is the sensor error times this number (FK is the inverse of
    // the length map): where it is large the loop cannot hold the accuracy it is asked for.
    const double cond = conditionNumber(lengthJacobian(sensors_.legs, pose));
    if (!(cond <= max_condition_))
      // Beyond ~1e12 the SVD only sees rounding: the layout is singular at this pose.
      return violation(
          cond < 1e12
              ? fmt::format(
                    "sensor conditioning: condition number {:.4g} above its max {:.4g} (the "
                    "sensors cannot resolve the pose accurately here)",
                    cond, max_condition_)
              : fmt::format("sensor conditioning: the sensor layout is singular here (condition "
                            "number {:.3g}, max {:.4g}): the sensors cannot resolve the pose",
                            cond, max_condition_));
  }
  return std::nullopt;
}

std::optional<PathViolation> PathChecker::checkMotion(const Motion& m, const UserFrame& frame,
                                                      const WorkspaceLimits& ws) const {
  const double T = m.duration();
  if (!std::isfinite(T) || T < 0) {
    PathViolation v;
    v.limit = "the motion's duration is not finite";
    v.on_path = true;
    return v;
  }
  auto at = [&](double t) -> std::optional<PathViolation> {
    auto v = checkPose(m.sample(t).pose, frame, ws);
    if (v) {
      v->on_path = true;
      v->time = t;
      v->fraction = T > 0 ? t / T : 0;
    }
    return v;
  };
  if (auto v = at(0)) return v;
  const Eigen::Vector3d pivot = frame.pivot();
  double t = 0, dt = T / 2;
  Pose prev = m.sample(0).pose;
  while (t < T) {
    const double next = std::min(T, t + dt);
    const Pose p = m.sample(next).pose;
    const double dc = (p.toBase(pivot) - prev.toBase(pivot)).norm();
    const double dr = rotationDistance(p, prev);
    // Adaptive step: halve until the poses are close enough, grow again on slow parts.
    if ((dc > kMaxStepTranslation || dr > kMaxStepRotation) && dt > 1e-9) {
      dt /= 2;
      continue;
    }
    if (auto v = at(next)) {
      // Bisect to where the limit is crossed, so the message names the crossing itself.
      double lo = t, hi = next;
      std::optional<PathViolation> first = v;
      for (int i = 0; i < 40 && hi - lo > 1e-6 * std::max(T, 1e-3); ++i) {
        const double mid = 0.5 * (lo + hi);
        if (auto w = at(mid)) {
          hi = mid;
          first = w;
        } else {
          lo = mid;
        }
      }
      return first;
    }
    t = next;
    prev = p;
    if (dc < 0.5 * kMaxStepTranslation && dr < 0.5 * kMaxStepRotation) dt *= 1.5;
  }
  return std::nullopt;
}

}  // namespace hexapod::trajectory
