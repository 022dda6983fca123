// Straight-line moves and controlled stops as Motions (docs/trajectory.md).
#include "hexapod/trajectory/motion.hpp"

#include "pivot_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

using detail::PivotState;

class MoveMotion final : public Motion {
 public:
  MoveMotion(const Pose& start, const Pose& goal, const Eigen::Vector3d& pivot,
             const MoveLimits& limits)
      : move_(start, goal, pivot, limits) {}
  PoseSample sample(double t) const override {
    return move_.sample(std::clamp(t, 0.0, duration()));
  }
  double duration() const override { return move_.duration(); }
  Pose goal() const override { return move_.goal(); }

 private:
  PointToPointMove move_;
};

void checkLimits(const Limits& l, const char* what) {
  for (double v : {l.velocity, l.acceleration, l.jerk})
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("MoveLimits.") + what +
                                  ": velocity, acceleration and jerk must be finite and > 0");
}

// Limits of a scalar x whose 6-vector of pivot motion is `dir` * x: the tighter of the
// translation and rotation limits, times `share` of the budget.
Limits scalarLimits(const Vector6d& dir, const MoveLimits& l, double share) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nt = dir.head<3>().norm(), nr = dir.tail<3>().norm();
  auto one = [&](double lt, double lr) {
    return share * std::min(nt > 0 ? lt / nt : inf, nr > 0 ? lr / nr : inf);
  };
  return {one(l.translation.velocity, l.rotation.velocity),
          one(l.translation.acceleration, l.rotation.acceleration),
          one(l.translation.jerk, l.rotation.jerk)};
}

// |x| in units of the limits `lt`, `lr` (the larger of the translation and rotation parts).
double limitNorm(const Vector6d& x, double lt, double lr) {
  return std::max(x.head<3>().norm() / lt, x.tail<3>().norm() / lr);
}

// Deceleration to rest in pivot coordinates: x(t) = d sigma(t) + e rho(t), x = [pivot
// displacement; rotation vector applied on the left of the start rotation]. d is the
// velocity at the start (sigma' = 1 there), e the part of the acceleration not along it
// (rho' = 0, rho'' = 1 there). On a straight-line move e = 0 and the stop stays on the line.
class StopMotion final : public Motion {
 public:
  StopMotion(const PoseSample& now, const Eigen::Vector3d& pivot, const MoveLimits& l)
      : pivot_(pivot) {
    checkLimits(l.translation, "translation");
    checkLimits(l.rotation, "rotation");
    if (!now.pose.position.allFinite() || !now.pose.rotation.coeffs().allFinite() ||
        !now.velocity.allFinite() || !now.acceleration.allFinite() || !pivot.allFinite() ||
        std::abs(now.pose.rotation.norm() - 1) > 1e-6)
      throw std::invalid_argument(
          "makeStop: the current sample and the pivot must be finite (unit quaternion)");
    start_ = detail::pivotState(now, pivot);
    Vector6d v, a;
    v << start_.dc, start_.w;
    a << start_.ddc, start_.dw;
    const double At = l.translation.acceleration, Ar = l.rotation.acceleration;
    const bool moving = limitNorm(v, l.translation.velocity, l.rotation.velocity) > 1e-12;
    // Split the acceleration into the part along the velocity and the rest, in an inner
    // product weighted by the limits so that metres and radians compare.
    Eigen::Matrix<double, 6, 1> w;
    w << Eigen::Vector3d::Constant(1 / (At * At)), Eigen::Vector3d::Constant(1 / (Ar * Ar));
    const double a_par = moving ? v.cwiseProduct(w).dot(a) / v.cwiseProduct(w).dot(v) : 0.0;
    const Vector6d a_perp = a - a_par * v;
    const double n_perp = limitNorm(a_perp, At, Ar);
    const double n_par = std::abs(a_par) * limitNorm(v, At, Ar);
    const bool sideways = n_perp > 1e-9;
    // Each part gets the share of the limits its acceleration has now, so the sum stays
    // within them (triangle inequality); a straight-line stop keeps the whole budget.
    const double f = !moving     ? 1.0
                     : !sideways ? 0.0
                                 : std::clamp(n_perp / (n_perp + n_par), 0.05, 0.95);
    if (moving) {
      d_ = v;
      along_ = ScalarStop(1.0, a_par, scalarLimits(v, l, 1 - f));
    }
    if (sideways) {
      e_ = a_perp;
      across_ = ScalarStop(0.0, 1.0, scalarLimits(a_perp, l, f));
    }
    duration_ = std::max(along_ ? along_->duration() : 0.0, across_ ? across_->duration() : 0.0);
    goal_ = at(duration_).pose.canonical();
  }

  PoseSample sample(double t) const override {
    if (t >= duration_) {
      PoseSample s;
      s.pose = goal_;
      s.s = 1;
      s.done = true;
      return s;
    }
    PoseSample s = at(std::max(t, 0.0));
    s.s = duration_ > 0 ? std::max(t, 0.0) / duration_ : 1;
    return s;
  }
  double duration() const override { return duration_; }
  Pose goal() const override { return goal_; }

 private:
  PoseSample at(double t) const {
    Vector6d x = Vector6d::Zero(), dx = Vector6d::Zero(), ddx = Vector6d::Zero();
    if (along_) {
      const ScalarSample s = along_->sample(t);
      x += d_ * s.position;
      dx += d_ * s.velocity;
      ddx += d_ * s.acceleration;
    }
    if (across_) {
      const ScalarSample s = across_->sample(t);
      x += e_ * s.position;
      dx += e_ * s.velocity;
      ddx += e_ * s.acceleration;
    }
    PivotState p;
    p.c = start_.c + x.head<3>();
    p.dc = dx.head<3>();
    p.ddc = ddx.head<3>();
    const Eigen::Vector3d phi = x.tail<3>();
    p.q = detail::expMap(phi) * start_.q;
    // Angular velocity of exp(phi) q0 to first order in phi (exact when phi keeps one axis,
    // as on a straight-line stop); phi stays at stopping-distance size (mrad).
    p.w = dx.tail<3>() + 0.5 * phi.cross(dx.tail<3>());
    p.dw = ddx.tail<3>() + 0.5 * phi.cross(ddx.tail<3>());
    return detail::poseSample(p, pivot_);
  }

  Eigen::Vector3d pivot_;
  PivotState start_;
  Vector6d d_ = Vector6d::Zero(), e_ = Vector6d::Zero();
  std::optional<ScalarStop> along_, across_;
  double duration_ = 0;
  Pose goal_;
};

}  // namespace

std::unique_ptr<Motion> makeMove(const Pose& start, const Pose& goal,
                                 const Eigen::Vector3d& pivot_platform, const MoveLimits& limits) {
  return std::make_unique<MoveMotion>(start, goal, pivot_platform, limits);
}

std::unique_ptr<Motion> makeStop(const PoseSample& now, const Eigen::Vector3d& pivot_platform,
                                 const MoveLimits& limits) {
  return std::make_unique<StopMotion>(now, pivot_platform, limits);
}

}  // namespace hexapod::trajectory
