#include "hexapod/design/loads.hpp"

#include <Eigen/LU>

namespace hexapod::design {

Vector6d legLoads(const LegSet& legs, const Pose& pose, const Payload& payload, double elevation) {
  return legForcesHoldingPayload(legs, pose, payload, gravityAtElevation(elevation));
}

Matrix6d stiffnessAboutPivot(const LegSet& legs, const Pose& pose, const Eigen::Vector3d& pivot,
                             const Vector6d& leg_stiffness) {
  const Matrix6d J = motionJacobian(legs, pose, pivot);
  return J.transpose() * leg_stiffness.asDiagonal() * J;
}

Vector6d axisStiffness(const Matrix6d& K) {
  const Matrix6d C = K.fullPivLu().inverse();
  return C.diagonal().cwiseInverse();
}

}  // namespace hexapod::design
