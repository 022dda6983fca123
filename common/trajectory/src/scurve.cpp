#include "hexapod/trajectory/scurve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

ScurveProfile::ScurveProfile(double distance, const Limits& l) : distance_(distance) {
  if (!(distance >= 0) || !std::isfinite(distance))
    throw std::invalid_argument("ScurveProfile: distance must be finite and >= 0");
  if (!(l.velocity > 0) || !(l.acceleration > 0) || !(l.jerk > 0) || !std::isfinite(l.velocity) ||
      !std::isfinite(l.acceleration) || !std::isfinite(l.jerk))
    throw std::invalid_argument("ScurveProfile: velocity, acceleration, jerk limits must be > 0");
  jerk_ = l.jerk;
  if (distance == 0) return;
  const double V = l.velocity, A = l.acceleration, J = l.jerk;
  // Acceleration phase that reaches V.
  if (V * J >= A * A) {
    tj_ = A / J;
    ta_ = tj_ + V / A;
  } else {
    tj_ = std::sqrt(V / J);
    ta_ = 2 * tj_;
  }
  if (distance >= V * ta_) {
    tv_ = distance / V - ta_;
  } else {
    // No cruise: distance = v_peak * ta with v_peak = J tj (ta - tj).
    tv_ = 0;
    if (distance >= 2 * A * A * A / (J * J)) {
      tj_ = A / J;
      ta_ = 0.5 * (tj_ + std::sqrt(tj_ * tj_ + 4 * distance / A));
    } else {
      tj_ = std::cbrt(distance / (2 * J));
      ta_ = 2 * tj_;
    }
  }
  a_peak_ = J * tj_;
  v_peak_ = J * tj_ * (ta_ - tj_);
}

ScalarSample ScurveProfile::accelerationPhase(double t) const {
  // Integrate the piecewise-constant jerk segment by segment (exact cubic pieces).
  const double J = jerk_;
  const double seg[4] = {tj_, ta_ - 2 * tj_, tj_, tv_};
  const double jerk[4] = {J, 0, -J, 0};
  double p = 0, v = 0, a = 0, start = 0;
  for (int i = 0; i < 4; ++i) {
    const double d = std::clamp(t - start, 0.0, seg[i]);
    const double j = jerk[i];
    const bool inside = t - start <= seg[i] || i == 3;
    if (inside) {
      return {p + v * d + a * d * d / 2 + j * d * d * d / 6, v + a * d + j * d * d / 2, a + j * d,
              d > 0 ? j : 0};
    }
    p += v * d + a * d * d / 2 + j * d * d * d / 6;
    v += a * d + j * d * d / 2;
    a += j * d;
    start += seg[i];
  }
  return {p, v, a, 0};
}

ScalarSample ScurveProfile::sample(double t) const {
  const double T = duration();
  if (!(t > 0) || distance_ == 0) return {0, 0, 0, 0};
  if (t >= T) return {distance_, 0, 0, 0};
  if (t <= ta_ + tv_) return accelerationPhase(t);
  // Deceleration is the mirror image: s(t) = D - s(T - t).
  const ScalarSample m = accelerationPhase(T - t);
  return {distance_ - m.position, m.velocity, -m.acceleration, m.jerk};
}

}  // namespace hexapod::trajectory
