#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/SVD>
#include <limits>

namespace hexapod {

Eigen::Matrix<double, 3, 6> legVectors(const LegSet& legs, const Pose& pose) {
  const Eigen::Matrix3d R = pose.R();
  Eigen::Matrix<double, 3, 6> L;
  for (int n = 0; n < 6; ++n) L.col(n) = R * legs.platform[n] + pose.position - legs.base[n];
  return L;
}

Vector6d legLengths(const LegSet& legs, const Pose& pose) {
  return legVectors(legs, pose).colwise().norm().transpose();
}

Eigen::Matrix<double, 3, 6> legDirections(const LegSet& legs, const Pose& pose) {
  return legVectors(legs, pose).colwise().normalized();
}

Matrix6d lengthJacobian(const LegSet& legs, const Pose& pose) {
  const Eigen::Matrix3d R = pose.R();
  Matrix6d J;
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d ra = R * legs.platform[n];
    const Eigen::Vector3d u = (ra + pose.position - legs.base[n]).normalized();
    J.block<1, 3>(n, 0) = u.transpose();
    J.block<1, 3>(n, 3) = ra.cross(u).transpose();
  }
  return J;
}

double conditionNumber(const Matrix6d& m) {
  const Eigen::JacobiSVD<Matrix6d> svd(m);
  const auto& s = svd.singularValues();
  if (!(s(5) > 0)) return std::numeric_limits<double>::infinity();
  return s(0) / s(5);
}

}  // namespace hexapod
