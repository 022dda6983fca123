#include "hexapod/design/joint_angles.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::design {

double lawOfCosinesAngle(double l0, double lf, double d) {
  const double c = (lf * lf + l0 * l0 - d * d) / (2.0 * lf * l0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double vectorAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

JointAngles jointAngles(const LegSetModel& set, const Pose& from, const Pose& to) {
  JointAngles out;
  const Eigen::Matrix3d R0t = from.R().transpose();
  const Eigen::Matrix3d Rft = to.R().transpose();
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d& b = set.legs.base[n];
    const Eigen::Vector3d& a = set.legs.platform[n];
    // Base joint: fixed at b; the platform joint moves from T0 to Tf (eq. 3).
    const Eigen::Vector3d t0 = from.toBase(a);
    const Eigen::Vector3d tf = to.toBase(a);
    const double l0 = (t0 - b).norm();
    const double lf = (tf - b).norm();
    out.base_swing(n) = lawOfCosinesAngle(l0, lf, (tf - t0).norm());
    // Platform joint: fixed at a in the platform frame; the base joint moves there.
    const Eigen::Vector3d b0 = R0t * (b - from.position);
    const Eigen::Vector3d bf = Rft * (b - to.position);
    out.platform_swing(n) = lawOfCosinesAngle((b0 - a).norm(), (bf - a).norm(), (bf - b0).norm());
    // Against the mounting axes (sense base -> platform joint).
    const Eigen::Vector3d u = tf - b;
    out.base_from_axis(n) = vectorAngle(u, set.base_axes[n]);
    out.platform_from_axis(n) = vectorAngle(Rft * u, set.platform_axes[n]);
  }
  return out;
}

}  // namespace hexapod::design
