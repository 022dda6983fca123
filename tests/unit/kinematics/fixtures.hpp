#pragma once
// Shared helpers for the kinematics unit tests: deterministic pose generators and the
// 100-mm hexapod fixture that reproduces the design paper's Table 1 (docs/kinematics.md).
#include "hexapod/kinematics/example_geometry.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/pose.hpp"

#include <random>

namespace hexapod::test {

inline Pose exampleHome() {
  Pose p;
  p.position = examples::homePosition();
  return p;
}

/// A pose displaced from home by up to `dp` (m, each axis) and `rot` (rad, each fixed axis).
inline Pose randomPose(std::mt19937& rng, double dp, double rot) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose p = exampleHome();
  p.position += Eigen::Vector3d(u(rng), u(rng), u(rng)) * dp;
  p.rotation = fromFixedXYZ({u(rng) * rot, u(rng) * rot, u(rng) * rot});
  return p;
}

inline double positionError(const Pose& a, const Pose& b) {
  return (a.position - b.position).norm();
}
inline double rotationError(const Pose& a, const Pose& b) { return rotationDistance(a, b); }

/// A 100-mm hexapod (legs 100 mm at home) built to reproduce the design paper's Table 1:
/// platform joints on r = 63.5 mm at 90 -+ 13.05 deg, -30 +- 13.05, -150 +- 13.05; base joints
/// on r = 90.6 mm at 90 -+ 46.95 deg, ...; home height 85.4967 mm; pivot at the platform
/// origin (the platform joint plane). Legs ordered as in the table.
inline LegSet paper100mmLegs() {
  const double ap = 13.05, ab = 46.95;
  const double t[6] = {90 - ap, -30 + ap, -30 - ap, -150 + ap, -150 - ap, 90 + ap};
  const double b[6] = {90 - ab, -30 + ab, -30 - ab, -150 + ab, -150 - ab, 90 + ab};
  LegSet legs;
  for (int n = 0; n < 6; ++n) {
    legs.base[n] = examples::polarPoint(0.0906, b[n]);
    legs.platform[n] = examples::polarPoint(0.0635, t[n]);
  }
  return legs;
}
inline double paper100mmHomeHeight() { return 0.08549665113186782; }

}  // namespace hexapod::test
