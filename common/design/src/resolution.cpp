#include "hexapod/design/resolution.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace hexapod::design {

Matrix6d resolutionTable(const LegSet& legs, const Pose& home, const Eigen::Vector3d& pivot,
                         const Vector6d& steps) {
  const Vector6d l0 = legLengths(legs, home);
  Matrix6d table;
  for (int i = 0; i < 6; ++i) {
    Vector6d m = Vector6d::Zero();
    m(i) = steps(i);
    table.col(i) = legLengths(legs, applyMotion(home, pivot, m)) - l0;
  }
  return table;
}

PlatformResolution platformResolution(const LegSet& legs, const Pose& pose,
                                      const Eigen::Vector3d& pivot, double leg_resolution,
                                      double singular_condition) {
  PlatformResolution out;
  const Matrix6d J = motionJacobian(legs, pose, pivot);
  out.condition = conditionNumber(J);
  if (!std::isfinite(out.condition) || out.condition > singular_condition) {
    out.singular = true;
    out.worst_case.setConstant(std::numeric_limits<double>::infinity());
    out.one_sigma.setConstant(std::numeric_limits<double>::infinity());
    return out;
  }
  const Matrix6d Jinv = J.fullPivLu().inverse();
  for (int k = 0; k < 6; ++k) {
    out.worst_case(k) = leg_resolution * Jinv.row(k).cwiseAbs().sum();
    out.one_sigma(k) = leg_resolution * Jinv.row(k).norm();
  }
  return out;
}

}  // namespace hexapod::design
