#include "hexapod/design/model.hpp"

#include "hexapod/kinematics/inverse.hpp"

namespace hexapod::design {

void setAxesFromHome(LegSetModel& set, const Pose& home) {
  const Eigen::Matrix<double, 3, 6> u = legDirections(set.legs, home);
  const Eigen::Matrix3d Rt = home.R().transpose();
  for (int n = 0; n < 6; ++n) {
    set.base_axes[n] = u.col(n);
    set.platform_axes[n] = Rt * u.col(n);
  }
}

Pose applyMotion(const Pose& from, const Eigen::Vector3d& pivot_platform, const Vector6d& m) {
  return poseFromPivotMotion(from, pivot_platform, m.head<3>(), fromFixedXYZ({m(3), m(4), m(5)}));
}

Matrix6d motionJacobian(const LegSet& legs, const Pose& pose,
                        const Eigen::Vector3d& pivot_platform) {
  // A small rotation theta about the pivot c moves the origin by theta x (P - c); retract()
  // rotates about the origin, so delta = [t + theta x (P - c); theta].
  const Eigen::Vector3d r = pose.position - pose.toBase(pivot_platform);
  Eigen::Matrix3d rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  Matrix6d T = Matrix6d::Identity();
  T.block<3, 3>(0, 3) = -rx;
  return lengthJacobian(legs, pose) * T;
}

const char* axisName(int axis) {
  static const char* names[] = {"x", "y", "z", "rx", "ry", "rz"};
  return (axis >= 0 && axis < 6) ? names[axis] : "?";
}

}  // namespace hexapod::design
