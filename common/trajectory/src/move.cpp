#include "hexapod/trajectory/move.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

void checkLimits(const Limits& l, const char* what) {
  for (double v : {l.velocity, l.acceleration, l.jerk})
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("MoveLimits.") + what +
                                  ": velocity, acceleration and jerk must be finite and > 0");
}

bool finite(const Pose& p) {
  return p.position.allFinite() && p.rotation.coeffs().allFinite() &&
         std::abs(p.rotation.norm() - 1.0) < 1e-6;
}

}  // namespace

PointToPointMove::PointToPointMove(const Pose& start, const Pose& goal,
                                   const Eigen::Vector3d& pivot_platform, const MoveLimits& limits)
    : start_(start.canonical()), goal_(goal.canonical()), pivot_(pivot_platform) {
  checkLimits(limits.translation, "translation");
  checkLimits(limits.rotation, "rotation");
  if (!finite(start) || !finite(goal) || !pivot_platform.allFinite())
    throw std::invalid_argument(
        "PointToPointMove: start, goal and pivot must be finite unit poses");
  pivot_start_ = start_.toBase(pivot_);
  pivot_delta_ = goal_.toBase(pivot_) - pivot_start_;
  const Eigen::AngleAxisd aa(goal_.rotation * start_.rotation.conjugate());
  angle_ = aa.angle();
  if (angle_ > M_PI) angle_ -= 2 * M_PI;  // shortest way
  axis_ = aa.axis();
  if (angle_ < 0) {
    angle_ = -angle_;
    axis_ = -axis_;
  }
  const double d = pivot_delta_.norm();
  // Scale the limits of each motion to the unit scalar s: the tighter one wins.
  const double inf = std::numeric_limits<double>::infinity();
  auto scaled = [&](double lt, double lr) {
    return std::min(d > 0 ? lt / d : inf, angle_ > 0 ? lr / angle_ : inf);
  };
  if (d > 0 || angle_ > 0) {
    Limits s;
    s.velocity = scaled(limits.translation.velocity, limits.rotation.velocity);
    s.acceleration = scaled(limits.translation.acceleration, limits.rotation.acceleration);
    s.jerk = scaled(limits.translation.jerk, limits.rotation.jerk);
    profile_ = ScurveProfile(1.0, s);
  } else {
    profile_ = ScurveProfile(0.0, Limits{1, 1, 1});
  }
}

PoseSample PointToPointMove::sample(double t) const {
  PoseSample out;
  if (!(t > 0)) {
    out.pose = start_;
    out.done = profile_.duration() <= 0;
    if (out.done) out.pose = goal_;
    return out;
  }
  if (t >= profile_.duration()) {
    out.pose = goal_;
    out.s = 1;
    out.done = true;
    return out;
  }
  const ScalarSample s = profile_.sample(t);
  out.s = s.position;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle_ * s.position, axis_));
  out.pose.rotation = (q * start_.rotation).normalized();
  const Eigen::Vector3d c = pivot_start_ + s.position * pivot_delta_;
  const Eigen::Vector3d rp = out.pose.rotation * pivot_;  // origin -> pivot, base frame
  out.pose.position = c - rp;
  // P = c - R p: P' = c' - w x Rp; P'' = c'' - w' x Rp - w x (w x Rp).
  const Eigen::Vector3d w = axis_ * (angle_ * s.velocity);
  const Eigen::Vector3d dw = axis_ * (angle_ * s.acceleration);
  out.velocity.head<3>() = pivot_delta_ * s.velocity - w.cross(rp);
  out.velocity.tail<3>() = w;
  out.acceleration.head<3>() = pivot_delta_ * s.acceleration - dw.cross(rp) - w.cross(w.cross(rp));
  out.acceleration.tail<3>() = dw;
  return out;
}

}  // namespace hexapod::trajectory
