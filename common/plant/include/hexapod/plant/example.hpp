#pragma once
// The example hexapod of docs/architecture.md (deploy/geometry/example.pbtxt) in code, for
// unit tests and as the benchmark's fallback when the file is not found: the geometry comes
// from hexapod/kinematics/example_geometry.hpp, the payload is added here. Services load the
// file; do not add parameters here.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/plant/plant.hpp"

namespace hexapod::plant::example {

LegSet actuators();       ///< base r 1.2 m, platform r 0.9 m, all joints in z = 0
LegSet sensors();         ///< crossed 6-6 `general` layout, base r 1.05 m, platform r 0.75 m
Payload payload();        ///< 5000 kg, COM (0,0,0.5) m, inertia diag(1667,1667,2500) kg m^2
Pose home();              ///< platform origin at (0, 0, 1.0) m, R = I
Eigen::Vector3d pivot();  ///< (0, 0, 0.5) m, platform frame
/// The example geometry's thermal block: steel actuators and structure (1.2e-5 /K), Invar
/// sensor bars and their mounting rings (1.2e-6 /K), reference 293.15 K, probes to 0.1 K.
ThermalModel thermal();
/// The example plant at home: these actuators, sensors and payload; every other field is
/// PlantParams' default.
PlantParams params();

}  // namespace hexapod::plant::example
