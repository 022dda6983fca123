#pragma once
// Test support: the velocity, acceleration and jerk of a sampled pose path, by finite
// differences at a fixed rate, of the pivot translation and of the rotation (angular
// velocity from successive orientations), independent of what the motion reports.
#include "hexapod/trajectory/motion.hpp"

#include <algorithm>
#include <functional>
#include <vector>

namespace hexapod::trajectory::test {

struct Extremes {
  double vt = 0, at = 0, jt = 0;  ///< m/s, m/s^2, m/s^3 (pivot)
  double vr = 0, ar = 0, jr = 0;  ///< rad/s ...
};

/// Differences of pose(t) sampled at t0, t0 + h, ..., t1.
inline Extremes sampledExtremes(const std::function<Pose(double)>& pose,
                                const Eigen::Vector3d& pivot, double t0, double t1,
                                double h = 1e-3) {
  std::vector<Eigen::Vector3d> vt, vr;  // at midpoints
  Pose prev = pose(t0);
  const int n = static_cast<int>(std::ceil((t1 - t0) / h));
  for (int i = 1; i <= n; ++i) {
    const Pose p = pose(t0 + i * h);
    vt.push_back((p.toBase(pivot) - prev.toBase(pivot)) / h);
    vr.push_back(difference(p, prev).tail<3>() / h);
    prev = p;
  }
  Extremes e;
  std::vector<Eigen::Vector3d> at, ar;
  for (std::size_t i = 0; i < vt.size(); ++i) {
    e.vt = std::max(e.vt, vt[i].norm());
    e.vr = std::max(e.vr, vr[i].norm());
    if (i > 0) {
      at.push_back((vt[i] - vt[i - 1]) / h);
      ar.push_back((vr[i] - vr[i - 1]) / h);
      e.at = std::max(e.at, at.back().norm());
      e.ar = std::max(e.ar, ar.back().norm());
    }
    if (i > 1) {
      e.jt = std::max(e.jt, ((at[i - 1] - at[i - 2]) / h).norm());
      e.jr = std::max(e.jr, ((ar[i - 1] - ar[i - 2]) / h).norm());
    }
  }
  return e;
}

inline Extremes sampledExtremes(const Motion& m, const Eigen::Vector3d& pivot, double h = 1e-3) {
  // A little past both ends so that a jump into or out of rest would show.
  return sampledExtremes([&](double t) { return m.sample(t).pose; }, pivot, -3 * h,
                         m.duration() + 3 * h, h);
}

/// Fraction by which the extremes exceed the limits (<= 0: within).
inline double excess(const Extremes& e, const MoveLimits& l) {
  const double r[] = {e.vt / l.translation.velocity,  e.at / l.translation.acceleration,
                      e.jt / l.translation.jerk,      e.vr / l.rotation.velocity,
                      e.ar / l.rotation.acceleration, e.jr / l.rotation.jerk};
  return *std::max_element(std::begin(r), std::end(r)) - 1;
}

inline double poseError(const Pose& a, const Pose& b) {
  return (a.position - b.position).norm() + rotationDistance(a, b);
}

}  // namespace hexapod::trajectory::test
