#pragma once
// The user frame of the TCS interface: base axes, origin at the pivot point's home position.
// A user pose is the pivot's translation from there and the platform's rotation about the
// pivot as rotations about the fixed base axes, X then Y then Z (R = Rz Ry Rx, FixedXYZ).
#include "hexapod/kinematics/pose.hpp"

namespace hexapod::trajectory {

struct UserPose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< m, pivot from its home position
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     ///< rad, rx, ry, rz (fixed XYZ)
  bool finite() const { return translation.allFinite() && rotation.allFinite(); }
};

class UserFrame {
 public:
  UserFrame() = default;
  /// pivot_platform: m, platform frame. Throws std::invalid_argument if not finite.
  UserFrame(const Pose& home, const Eigen::Vector3d& pivot_platform);

  /// The platform pose (base frame) of a user pose: home, rotated about the pivot, translated.
  Pose toBase(const UserPose& u) const;
  /// The inverse of toBase (rotation angles in (-pi, pi], ry in [-pi/2, pi/2]).
  UserPose fromBase(const Pose& p) const;
  /// u composed with an offset: rotation about the pivot (fixed axes, applied after u's
  /// rotation) and translation added, as CMD_MOVE_RELATIVE defines it.
  UserPose offset(const UserPose& u, const UserPose& by) const;

  const Pose& home() const { return home_; }
  const Eigen::Vector3d& pivot() const { return pivot_; }  ///< platform frame

 private:
  Pose home_;
  Eigen::Vector3d pivot_ = Eigen::Vector3d::Zero();
};

}  // namespace hexapod::trajectory
