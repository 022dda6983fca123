#pragma once
// The example geometry of docs/architecture.md built in code (no config library needed).
#include "hexapod/design/model.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <cmath>

namespace hexapod::test {

inline Points6 ring(double r, const double (&deg)[6]) {
  Points6 p;
  for (int n = 0; n < 6; ++n) {
    const double a = deg[n] * M_PI / 180.0;
    p[n] = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
  }
  return p;
}

inline LegSet exampleActuators() {
  return {ring(1.2, {-15, 15, 105, 135, 225, 255}), ring(0.9, {-45, 45, 75, 165, 195, 285})};
}

inline LegSet exampleSensors() {
  return {ring(1.05, {40, 80, 160, 200, 280, 320}), ring(0.75, {100, 20, 220, 140, 340, 260})};
}

/// The paper's similar layout: base joints alternating on 1.04 / 1.06 m circles, mu = 0.7.
inline LegSet similarSensors() {
  LegSet s;
  const double deg[6] = {40, 80, 160, 200, 280, 320};
  for (int n = 0; n < 6; ++n) {
    const double r = (n % 2 == 0) ? 1.04 : 1.06;
    const double a = deg[n] * M_PI / 180.0;
    s.base[n] = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
    s.platform[n] = 0.7 * s.base[n];
  }
  return s;
}

inline Pose exampleHome() {
  Pose p;
  p.position = Eigen::Vector3d(0, 0, 1.0);
  return p;
}

inline Payload examplePayload() {
  Payload p;
  p.mass = 5000;
  p.com_platform = Eigen::Vector3d(0, 0, 0.5);
  p.inertia_com = Eigen::Vector3d(1667, 1667, 2500).asDiagonal();
  return p;
}

inline design::DesignModel exampleModel() {
  design::DesignModel m;
  m.home = exampleHome();
  m.pivot = Eigen::Vector3d(0, 0, 0.5);
  m.actuators.name = "actuator";
  m.actuators.legs = exampleActuators();
  m.actuators.min_length = 1.1744722763 - 0.25;
  m.actuators.max_length = 1.1744722763 + 0.25;
  m.actuators.max_base_joint_angle = m.actuators.max_platform_joint_angle = 0.35;
  m.actuators.leg_diameter = 0.12;
  m.sensors.name = "sensor";
  m.sensors.legs = exampleSensors();
  m.sensors.min_length = 1.3702189606 - 0.25;
  m.sensors.max_length = 1.3702189606 + 0.25;
  m.sensors.max_base_joint_angle = m.sensors.max_platform_joint_angle = 0.35;
  m.sensors.leg_diameter = 0.04;
  design::setAxesFromHome(m.actuators, m.home);
  design::setAxesFromHome(m.sensors, m.home);
  return m;
}

}  // namespace hexapod::test
