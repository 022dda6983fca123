#pragma once
// Small helpers shared by the two control laws (internal).
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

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

}  // namespace hexapod::control::detail
