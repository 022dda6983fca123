#pragma once
// Statics and stiffness of a leg set (design paper section 3.3).
#include "hexapod/kinematics/inverse.hpp"

#include <initializer_list>

namespace hexapod {

struct Payload {
  double mass = 0;                                         ///< kg
  Eigen::Vector3d com_platform = Eigen::Vector3d::Zero();  ///< m, platform frame
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();   ///< kg m^2 about the COM, platform axes
};

/// Gravity in the base frame for a telescope at `elevation` (rad). Convention: the base Z
/// axis is the telescope's optical axis and the elevation axis is parallel to base X; at the
/// zenith (pi/2) g = (0, 0, -g0); at the horizon (0) g = (0, -g0, 0).
Eigen::Vector3d gravityAtElevation(double elevation, double g0 = 9.80665);

/// Leg forces (N, + pushes the platform away from the base, i.e. compression) that hold the
/// payload at `pose` against gravity: J^T f = -(gravity wrench). Throws KinematicsError if
/// the legs are singular at the pose.
Vector6d legForcesHoldingPayload(const LegSet& legs, const Pose& pose, const Payload& payload,
                                 const Eigen::Vector3d& gravity_base);

/// Series springs (design paper eq. 4): 1/K_T = sum 1/K_i (N/m).
double seriesStiffness(std::initializer_list<double> k);

/// 6x6 Cartesian stiffness K = J^T diag(k) J for the retract() parameterisation:
/// [N/m, N/rad; N m/m, N m/rad], for per-leg axial stiffnesses k (N/m).
Matrix6d cartesianStiffness(const LegSet& legs, const Pose& pose, const Vector6d& leg_stiffness);

}  // namespace hexapod
