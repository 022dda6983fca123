#pragma once
// Shared fixtures of the control tests: the deployed inertia-weighted law on the example
// geometry, and a law input from a plant sensor reading.
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"

#include <cmath>

namespace hexapod::test {

/// Example geometry, zenith gravity, inertia-weighted PID (crossover 100 rad/s, PI zero 20 rad/s).
inline control::DecoupledParams exampleWeightedLaw() {
  control::DecoupledParams p;
  p.sensors = plant::example::sensors();
  p.actuators = plant::example::actuators();
  p.payload = plant::example::payload();
  p.gravity = gravityAtElevation(M_PI / 2);
  p.pid = control::pidFromBandwidth(100.0, 20.0, 10.0);
  p.inertia_weighting = true;
  return p;
}

/// Measured side of a law input: the reading's time and lengths, the true pose as a valid estimate.
inline control::DecoupledInput inputFrom(const plant::SensorReading& r, const Pose& true_pose) {
  control::DecoupledInput in;
  in.now = in.sensor_time = in.setpoint_time = r.time;
  in.measured_lengths = r.lengths;
  in.sensors_ok = r.allOk();
  in.pose = true_pose;
  in.pose_valid = true;
  return in;
}

}  // namespace hexapod::test
