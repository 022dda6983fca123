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
  if (!std::isfinite(duration()) || !std::isfinite(v_peak_))
    throw std::invalid_argument(
        "ScurveProfile: the distance is too large for the limits (the profile overflows)");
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

ScalarStop::ScalarStop(double v0, double a0, const Limits& l) : v0_(v0), a0_(a0) {
  if (!std::isfinite(v0) || !std::isfinite(a0))
    throw std::invalid_argument("ScalarStop: start velocity and acceleration must be finite");
  if (!(l.acceleration > 0) || !(l.jerk > 0) || !std::isfinite(l.acceleration) ||
      !std::isfinite(l.jerk))
    throw std::invalid_argument("ScalarStop: acceleration and jerk limits must be finite and > 0");
  const double A = l.acceleration, J = l.jerk;
  // Velocity left if the acceleration went to zero at full jerk right now: its sign says
  // whether the stop decelerates (the usual case) or has to come back.
  const double v_stop = v0 + a0 * std::abs(a0) / (2 * J);
  if (v_stop == 0 && std::abs(a0) == 0) return;
  const double sign = v_stop >= 0 ? 1.0 : -1.0;
  const double v = sign * v0, a = sign * a0;  // now v + a|a|/2J >= 0
  // Segments: a -> -ap (jerk -+J), hold -ap for t2, -ap -> 0 (jerk +J). The velocity balance
  // v + (a^2 - ap^2)/2J [first segment, if it ramps down] - ap t2 - ap^2/2J = 0.
  double ap = 0, t2 = 0;
  if (a >= -A) {
    // First segment at jerk -J: v + a^2/2J - ap^2/J - ap t2 = 0.
    const double need = v + a * a / (2 * J);
    if (need >= A * A / J) {
      ap = A;
      t2 = (need - A * A / J) / A;
    } else {
      ap = std::sqrt(std::max(0.0, J * need));
    }
    t_[0] = (a + ap) / J;
    jerk_[0] = -sign * J;
  } else {
    // Decelerating harder than the limit: ease off to -A at +J first, then hold, then end.
    ap = A;
    t_[0] = (-A - a) / J;
    jerk_[0] = sign * J;
    const double v1 = v + (A * A - a * a) / (2 * J);  // velocity at the end of segment 0
    t2 = std::max(0.0, (v1 - A * A / (2 * J)) / A);
  }
  t_[0] = std::max(0.0, t_[0]);
  t_[1] = t2;
  t_[2] = ap / J;
  jerk_[1] = 0;
  jerk_[2] = sign * J;
  double p = 0, vv = v0, aa = a0;
  for (int i = 0; i < 3; ++i) {
    const double d = t_[i], j = jerk_[i];
    p += vv * d + aa * d * d / 2 + j * d * d * d / 6;
    vv += aa * d + j * d * d / 2;
    aa += j * d;
  }
  distance_ = p;
  // Extreme states against tiny limits overflow; refuse them rather than return inf or NaN.
  if (!std::isfinite(duration()) || !std::isfinite(distance_) || !std::isfinite(vv) ||
      !std::isfinite(aa))
    throw std::invalid_argument(
        "ScalarStop: the state is too large for the limits (the stop overflows)");
}

ScalarSample ScalarStop::sample(double t) const {
  double p = 0, v = v0_, a = a0_;
  if (!(t > 0)) return {0, v, a, 0};
  // At rest by construction; the rounding residue of v and a is dropped so rest is exact.
  if (t >= duration()) return {distance_, 0, 0, 0};
  double start = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::min(t - start, t_[i]);
    const double j = jerk_[i];
    if (t - start <= t_[i]) {
      return {p + v * d + a * d * d / 2 + j * d * d * d / 6, v + a * d + j * d * d / 2, a + j * d,
              d > 0 ? j : 0};
    }
    p += v * d + a * d * d / 2 + j * d * d * d / 6;
    v += a * d + j * d * d / 2;
    a += j * d;
    start += t_[i];
  }
  return {distance_, 0, 0, 0};
}

}  // namespace hexapod::trajectory
