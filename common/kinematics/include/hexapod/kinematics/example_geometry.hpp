#pragma once
// The example geometry of docs/architecture.md in code, for unit tests and benchmarks
// (deploy/geometry/example.pbtxt is what services load; keep the numbers in step).
#include "hexapod/kinematics/geometry.hpp"

#include <cmath>
#include <numbers>

namespace hexapod::examples {

inline Eigen::Vector3d polarPoint(double radius, double deg, double z = 0.0) {
  const double a = deg * std::numbers::pi / 180.0;
  return {radius * std::cos(a), radius * std::sin(a), z};
}

/// Actuators: base radius 1.2 m at -15, 15, 105, 135, 225, 255 deg; platform radius 0.9 m at
/// -45, 45, 75, 165, 195, 285 deg. Home: platform origin at (0, 0, 1.0), R = I.
inline LegSet actuators() {
  const double b[6] = {-15, 15, 105, 135, 225, 255};
  const double p[6] = {-45, 45, 75, 165, 195, 285};
  LegSet legs;
  for (int n = 0; n < 6; ++n) {
    legs.base[n] = polarPoint(1.2, b[n]);
    legs.platform[n] = polarPoint(0.9, p[n]);
  }
  return legs;
}

/// Sensors, general layout (crossed pairs between the actuators): base joints at 40, 80, 160,
/// 200, 280, 320 deg, platform joints at 100, 20, 220, 140, 340, 260 deg; even sensors at
/// base/platform radii 1.1/0.8 m, odd ones at 1.0/0.7 m so the crossed lines of a pair miss
/// each other by 80 mm.
inline SensorGeometry generalSensors() {
  const double b[6] = {40, 80, 160, 200, 280, 320};
  const double p[6] = {100, 20, 220, 140, 340, 260};
  LegSet legs;
  for (int n = 0; n < 6; ++n) {
    legs.base[n] = polarPoint(n % 2 == 0 ? 1.1 : 1.0, b[n]);
    legs.platform[n] = polarPoint(n % 2 == 0 ? 0.8 : 0.7, p[n]);
  }
  return makeGeneralGeometry(legs);
}

/// The paper's 'similar' layout on the same angles: base joints alternately on radii 1.05 and
/// 1.051 m (the paper's 1 mm apart), mu = 0.75 / 1.05.
inline SensorGeometry similarSensors() {
  const double b[6] = {40, 80, 160, 200, 280, 320};
  std::array<Eigen::Vector2d, 6> xy;
  for (int n = 0; n < 6; ++n) xy[n] = polarPoint(n % 2 == 0 ? 1.05 : 1.051, b[n]).head<2>();
  return makeSimilarGeometry(0.75 / 1.05, xy);
}

inline Eigen::Vector3d homePosition() { return {0.0, 0.0, 1.0}; }
inline Eigen::Vector3d pivot() { return {0.0, 0.0, 0.5}; }  ///< platform frame

}  // namespace hexapod::examples
