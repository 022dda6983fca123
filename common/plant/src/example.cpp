#include "hexapod/plant/example.hpp"

#include "hexapod/kinematics/example_geometry.hpp"

namespace hexapod::plant::example {

LegSet actuators() { return examples::actuators(); }

LegSet sensors() { return examples::generalSensors().legs; }

Payload payload() {
  Payload p;
  p.mass = 5000;
  p.com_platform = Eigen::Vector3d(0, 0, 0.5);
  p.inertia_com = Eigen::Vector3d(1667, 1667, 2500).asDiagonal();
  return p;
}

Pose home() {
  Pose p;
  p.position = examples::homePosition();
  return p;
}

Eigen::Vector3d pivot() { return examples::pivot(); }

ThermalModel thermal() {
  ThermalModel m;
  m.reference_temperature = 293.15;
  m.actuator_expansion = 1.2e-5;
  m.structure_expansion = 1.2e-5;
  m.sensor_mount_expansion = 1.2e-6;
  m.sensor_bar_expansion = 1.2e-6;
  m.temperature_error = 0.1;
  return m;
}

PlantParams params() {
  PlantParams p;
  p.actuators = actuators();
  p.sensors = sensors();
  p.payload = payload();
  p.initial_pose = home();
  return p;
}

}  // namespace hexapod::plant::example
