#include "hexapod/kinematics/inverse.hpp"
#include "solver_detail.hpp"

#include <Eigen/SVD>
#include <cmath>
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

ConditionBound conditionBound(const Matrix6d& m) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  ConditionBound b{inf, inf};
  if (!m.allFinite()) return b;
  // An exactly singular m gives a zero pivot: reported as inf.
  const double ni = detail::Lu6(m).inverseFrobeniusNorm();
  if (!std::isfinite(ni)) return b;
  b.inverse_norm = ni;
  b.condition = m.norm() * ni;
  if (!std::isfinite(b.condition)) b.condition = inf;
  return b;
}

}  // namespace hexapod
