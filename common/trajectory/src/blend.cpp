// A new goal during a motion (docs/trajectory.md, "Blend"): the running motion is stopped
// under control and, superposed on that stop, a straight-line correction carries the stop's
// end point to the new goal. Both parts start together, each on its own share of the
// acceleration and jerk limits, so their sum stays within those by construction; the speed
// of the sum is checked by sampling.
#include "hexapod/trajectory/motion.hpp"

#include "pivot_state.hpp"

#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

using detail::PivotState;

// The stop gets 1 - f of the limits, the correction f. f <= 1/2 keeps the speed of the sum
// from rising at the switch: the stop's deceleration grows at least as fast as the
// correction's acceleration.
constexpr double kShare = 0.5;

// The tangential acceleration (speed rising) of a sample in pivot coordinates, in units of
// the limits so that metres and radians compare.
double speedRate(const PoseSample& s, const Eigen::Vector3d& pivot, const MoveLimits& l) {
  const PivotState p = detail::pivotState(s, pivot);
  return p.dc.dot(p.ddc) / (l.translation.velocity * l.translation.acceleration) +
         p.w.dot(p.dw) / (l.rotation.velocity * l.rotation.acceleration);
}

// Velocity limits times `velocity`, acceleration and jerk limits times `share`; rotation
// limits besides times `rotation`.
MoveLimits scaled(const MoveLimits& l, double velocity, double share, double rotation) {
  MoveLimits s = l;
  s.translation.velocity *= velocity;
  s.rotation.velocity *= velocity * rotation;
  for (double* v : {&s.translation.acceleration, &s.translation.jerk}) *v *= share;
  for (double* v : {&s.rotation.acceleration, &s.rotation.jerk}) *v *= share * rotation;
  return s;
}

class BlendMotion final : public Motion {
 public:
  BlendMotion(std::shared_ptr<const Motion> current, double t_now, const Pose& goal,
              const Eigen::Vector3d& pivot, const MoveLimits& l, double share,
              double velocity_share)
      : current_(std::move(current)), t_now_(t_now), pivot_(pivot), goal_(goal.canonical()) {
    // While the running motion still speeds up, a stop would first have to take that
    // acceleration out on a smaller jerk budget than it was planned with, and overshoot the
    // velocity limit; so the running motion goes on until its speed stops rising.
    const double t_end = current_->duration();
    double t = t_now;
    if (t < t_end && speedRate(current_->sample(t), pivot, l) > 0) {
      double lo = t, hi = t;
      while (hi < t_end && speedRate(current_->sample(hi), pivot, l) > 0) {
        lo = hi;
        hi = std::min(t_end, hi + 1e-3);
      }
      for (int i = 0; i < 50 && hi - lo > 1e-10; ++i) {
        const double mid = 0.5 * (lo + hi);
        (speedRate(current_->sample(mid), pivot, l) > 0 ? lo : hi) = mid;
      }
      t = hi;
    }
    tau0_ = t - t_now;
    // Composing two rotations adds cross terms (w_corr x w_stop and its derivatives) to the
    // angular acceleration and jerk; the rotation budget is shrunk by their bound.
    const double Vr = l.rotation.velocity, Ar = l.rotation.acceleration, Jr = l.rotation.jerk,
                 f = share, fv = velocity_share;
    const double k =
        std::min(Ar / (Ar + fv * Vr * Vr),
                 Jr / (Jr + f * Ar * Vr + fv * fv * Vr * Vr * Vr + 2 * fv * (1 - f) * Vr * Ar));
    stop_ = makeStop(current_->sample(t), pivot, scaled(l, 1 - f, 1 - f, k));
    end_of_stop_ = detail::pivotState(stop_->sample(stop_->duration()), pivot);
    correction_ = PointToPointMove(stop_->goal(), goal_, pivot, scaled(l, fv, f, k));
    duration_ = tau0_ + std::max(stop_->duration(), correction_.duration());
  }

  PoseSample sample(double tau) const override {
    if (tau >= duration_) {
      PoseSample s;
      s.pose = goal_;
      s.s = 1;
      s.done = true;
      return s;
    }
    if (tau < tau0_) {
      PoseSample s = current_->sample(t_now_ + std::max(tau, 0.0));
      s.done = false;
      s.s = 0;
      return s;
    }
    const double u = tau - tau0_;
    const PivotState st = detail::pivotState(stop_->sample(u), pivot_);
    const PoseSample cs = correction_.sample(u);
    const PivotState co = detail::pivotState(cs, pivot_);
    // Translation of the pivot: a plain sum. Rotation: the correction's rotation so far (Q,
    // about one axis) applied on the left of the stop's.
    const Eigen::Quaterniond Q = (co.q * end_of_stop_.q.conjugate()).normalized();
    const Eigen::Vector3d qw = Q * st.w;
    PivotState p;
    p.c = st.c + (co.c - end_of_stop_.c);
    p.dc = st.dc + co.dc;
    p.ddc = st.ddc + co.ddc;
    p.q = Q * st.q;
    p.w = co.w + qw;
    p.dw = co.dw + co.w.cross(qw) + Q * st.dw;
    PoseSample s = detail::poseSample(p, pivot_);
    s.s = cs.s;
    return s;
  }
  double duration() const override { return duration_; }
  Pose goal() const override { return goal_; }

  // The speed of the sum, sampled: the triangle inequality covers acceleration and jerk,
  // but the speeds of the two parts can add up in unusual limit ratios. Only while the stop
  // runs: after it the correction alone moves, within its own limits.
  bool speedWithin(const MoveLimits& l) const {
    constexpr double h = 1e-4;
    const int n = static_cast<int>(std::ceil(std::min(stop_->duration(), duration_ - tau0_) / h));
    for (int i = 0; i <= n; ++i) {
      const PivotState p = detail::pivotState(sample(tau0_ + i * h), pivot_);
      // Between samples a maximum of the speed exceeds the samples by at most
      // (|j| + |a|^2 / |v|) h^2 / 8: ~1e-8 of the limit near it.
      if (p.dc.norm() > l.translation.velocity * (1 + 1e-7) ||
          p.w.norm() > l.rotation.velocity * (1 + 1e-7))
        return false;
    }
    return true;
  }

 private:
  std::shared_ptr<const Motion> current_;
  double t_now_;
  Eigen::Vector3d pivot_;
  Pose goal_;
  double tau0_ = 0;
  std::unique_ptr<Motion> stop_;
  PivotState end_of_stop_;
  PointToPointMove correction_{Pose{}, Pose{}, Eigen::Vector3d::Zero(), MoveLimits{}};
  double duration_ = 0;
};

bool validPose(const Pose& p) {
  return p.position.allFinite() && p.rotation.coeffs().allFinite() &&
         std::abs(p.rotation.norm() - 1) < 1e-6;
}

}  // namespace

std::unique_ptr<Motion> makeBlend(const std::shared_ptr<const Motion>& current, double t_now,
                                  const Pose& goal, const Eigen::Vector3d& pivot_platform,
                                  const MoveLimits& limits) {
  if (!current) throw std::invalid_argument("makeBlend: no running motion");
  if (!std::isfinite(t_now))
    throw std::invalid_argument("makeBlend: the switch time is not finite");
  if (!validPose(goal) || !pivot_platform.allFinite())
    throw std::invalid_argument("makeBlend: goal and pivot must be finite (unit quaternion)");
  const double t = std::max(t_now, 0.0);
  const PoseSample now = current->sample(t);
  // At rest (finished, or not yet started): an ordinary move from here.
  if (t >= current->duration() || (now.velocity.norm() == 0 && now.acceleration.norm() == 0))
    return makeMove(now.pose, goal, pivot_platform, limits);
  // The correction first tries the full velocity limit (it cruises at full speed once the
  // stop is over); if the two speeds add up beyond the limit while the stop runs, less.
  const double tries[][2] = {{kShare, 1.0},
                             {kShare, 0.75},
                             {kShare, kShare},
                             {kShare / 2, kShare / 2},
                             {kShare / 4, kShare / 4}};
  for (const auto& s : tries) {
    auto b = std::make_unique<BlendMotion>(current, t, goal, pivot_platform, limits, s[0], s[1]);
    if (b->speedWithin(limits)) return b;
  }
  throw std::invalid_argument("makeBlend: no blend within the velocity limits from this state");
}

}  // namespace hexapod::trajectory
