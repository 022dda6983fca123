#include "hexapod/trajectory/user_frame.hpp"

#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

Eigen::Quaterniond rotationOf(const UserPose& u) {
  return fromFixedXYZ({u.rotation.x(), u.rotation.y(), u.rotation.z()});
}

Eigen::Vector3d anglesOf(const Eigen::Quaterniond& q) {
  const FixedXYZ r = toFixedXYZ(q);
  return {r.rx, r.ry, r.rz};
}

}  // namespace

UserFrame::UserFrame(const Pose& home, const Eigen::Vector3d& pivot_platform)
    : home_(home.canonical()), pivot_(pivot_platform) {
  if (!home.position.allFinite() || !home.rotation.coeffs().allFinite() ||
      std::abs(home.rotation.norm() - 1.0) > 1e-6)
    throw std::invalid_argument("UserFrame: home must be a finite pose with a unit quaternion");
  if (!pivot_platform.allFinite()) throw std::invalid_argument("UserFrame: pivot must be finite");
}

Pose UserFrame::toBase(const UserPose& u) const {
  return poseFromPivotMotion(home_, pivot_, u.translation, rotationOf(u)).canonical();
}

UserPose UserFrame::fromBase(const Pose& p) const {
  UserPose u;
  // The pivot point of the platform, where it is now minus where it is at home.
  u.translation = p.toBase(pivot_) - home_.toBase(pivot_);
  u.rotation = anglesOf(p.rotation.normalized() * home_.rotation.conjugate());
  return u;
}

UserPose UserFrame::offset(const UserPose& u, const UserPose& by) const {
  UserPose out;
  out.translation = u.translation + by.translation;
  // Fixed axes: the offset's rotation acts on the already rotated platform, so it multiplies
  // from the left. Adding the angles instead would only be right about a single axis.
  out.rotation = anglesOf(rotationOf(by) * rotationOf(u));
  return out;
}

}  // namespace hexapod::trajectory
