#pragma once
// Leg loads and stiffness (design paper section 3.3), on top of hexapod/kinematics/statics.hpp.
#include "hexapod/design/model.hpp"
#include "hexapod/kinematics/statics.hpp"

namespace hexapod::design {

/// Leg forces (N, + compression) holding `payload` at `pose` with the telescope at
/// `elevation` (rad; gravityAtElevation). Throws KinematicsError where the legs are singular.
Vector6d legLoads(const LegSet& legs, const Pose& pose, const Payload& payload, double elevation);

/// The Cartesian stiffness of cartesianStiffness() (retract() coordinates, about the platform
/// origin) re-expressed for motions about the pivot (applyMotion coordinates):
/// K_pivot = T^T K T with motionJacobian = lengthJacobian * T.
Matrix6d stiffnessAboutPivot(const LegSet& legs, const Pose& pose, const Eigen::Vector3d& pivot,
                             const Vector6d& leg_stiffness);

/// Stiffness along each axis alone when only that axis is loaded: 1 / (K^-1)_kk (N/m, N m/rad).
Vector6d axisStiffness(const Matrix6d& K);

}  // namespace hexapod::design
