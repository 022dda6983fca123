#pragma once
// Platform pose: p_base = R p_platform + position, R from a unit quaternion (w, x, y, z).
#include "hexapod/kinematics/types.hpp"

namespace hexapod {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< m, base frame
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< platform -> base

  Eigen::Matrix3d R() const { return rotation.toRotationMatrix(); }
  /// A platform-frame point expressed in the base frame.
  Eigen::Vector3d toBase(const Eigen::Vector3d& p_platform) const {
    return rotation * p_platform + position;
  }
  /// Quaternion normalised with w >= 0 (q and -q are the same rotation).
  Pose canonical() const;
};

/// Small displacement applied on the left, in the base frame: position += d.head<3>(),
/// R = exp([d.tail<3>()]x) R. This is the parameterisation every Jacobian here uses.
Pose retract(const Pose& pose, const Vector6d& delta);
/// [a.position - b.position; rotation vector of a.R b.R^T] (base frame); retract(b, it) == a.
Vector6d difference(const Pose& a, const Pose& b);
/// Angle of the rotation taking b to a (rad).
double rotationDistance(const Pose& a, const Pose& b);

/// The paper's 1-3-2 (X-Z-Y) Euler sequence: first phi about X, then theta about the new Z,
/// then psi about the new Y: R = Ry(psi) Rz(theta) Rx(phi)  (seed paper 000, its eq. 15).
struct EulerXZY {
  double phi = 0, theta = 0, psi = 0;  ///< rad
};
Eigen::Quaterniond fromEulerXZY(const EulerXZY& e);
/// theta in [-pi/2, pi/2]; at theta = +-pi/2 (gimbal lock) phi is set to 0.
EulerXZY toEulerXZY(const Eigen::Quaterniond& q);

/// Rotations about the fixed base axes, applied X first, then Y, then Z:
/// R = Rz(rz) Ry(ry) Rx(rx). This is the convention of user-facing rx, ry, rz everywhere.
struct FixedXYZ {
  double rx = 0, ry = 0, rz = 0;  ///< rad
};
Eigen::Quaterniond fromFixedXYZ(const FixedXYZ& r);
FixedXYZ toFixedXYZ(const Eigen::Quaterniond& q);

/// Rotate the platform by q_rot (fixed base axes) about a point attached to the platform,
/// given in the platform frame: that point stays where it is in the base frame.
Pose rotateAboutPivot(const Pose& pose, const Eigen::Quaterniond& q_rot,
                      const Eigen::Vector3d& pivot_platform);

/// Pose of the user frame: a pose given as (translation t, rotation q) of the pivot point.
/// Platform pose = home composed with a rotation q about the pivot and a translation t.
Pose poseFromPivotMotion(const Pose& home, const Eigen::Vector3d& pivot_platform,
                         const Eigen::Vector3d& translation, const Eigen::Quaterniond& q_rot);

}  // namespace hexapod
