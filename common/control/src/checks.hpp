#pragma once
// Small helpers shared by the two control laws (internal).
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod::control::detail {

inline bool finitePose(const Pose& p) noexcept {
  if (!p.position.allFinite() || !p.rotation.coeffs().allFinite()) return false;
  return std::abs(p.rotation.squaredNorm() - 1.0) < 1e-6;
}

inline void requirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(name) + " must be finite and > 0");
}

inline void requireLegs(const LegSet& legs, const char* name) {
  for (int n = 0; n < 6; ++n)
    if (!legs.base[n].allFinite() || !legs.platform[n].allFinite())
      throw std::invalid_argument(std::string(name) + ": joint of leg " + std::to_string(n + 1) +
                                  " is not finite");
}

/// Actuator forces holding the payload at `pose` (zero when the feed-forward is off). False
/// when the legs are singular there or the result is not finite; `out` is then untouched.
inline bool gravityFeedForward(bool enabled, const LegSet& actuators, const Pose& pose,
                               const Payload& payload, const Eigen::Vector3d& gravity,
                               Vector6d& out) noexcept {
  if (!enabled) {
    out.setZero();
    return true;
  }
  try {
    const Vector6d f = legForcesHoldingPayload(actuators, pose, payload, gravity);
    if (!f.allFinite()) return false;
    out = f;
    return true;
  } catch (...) {
    return false;
  }
}

/// Clamps each channel to +-limit; returns the mask of clamped channels.
inline std::uint8_t clampForces(Vector6d& f, const Vector6d& limit) noexcept {
  std::uint8_t mask = 0;
  for (int n = 0; n < 6; ++n) {
    if (f(n) > limit(n)) {
      f(n) = limit(n);
      mask |= static_cast<std::uint8_t>(1u << n);
    } else if (f(n) < -limit(n)) {
      f(n) = -limit(n);
      mask |= static_cast<std::uint8_t>(1u << n);
    }
  }
  return mask;
}

/// Mass matrix of the payload about the platform origin, base frame, for the retract()
/// parameterisation: wrench [force; moment about the origin] = M [a_origin; alpha].
inline Matrix6d payloadMassMatrix(const Payload& m, const Pose& pose) noexcept {
  const Eigen::Matrix3d R = pose.R();
  const Eigen::Vector3d c = R * m.com_platform;
  Eigen::Matrix3d C;
  C << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  Matrix6d M;
  M.topLeftCorner<3, 3>() = m.mass * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -m.mass * C;
  M.bottomLeftCorner<3, 3>() = m.mass * C;
  M.bottomRightCorner<3, 3>() = R * m.inertia_com * R.transpose() - m.mass * C * C;
  return M;
}

}  // namespace hexapod::control::detail
