// Wrench equivalence (seed 000 section 3.4, design point 5, docs/kinematics.md): moments about a
// point on each line of action. C = J_a^T, D = J_s^T F_v, both about the platform origin.
#include "hexapod/kinematics/wrench.hpp"

#include <Eigen/SVD>

namespace hexapod {

bool actuatorForcesFromVirtual(const LegSet& actuators, const LegSet& sensors, const Pose& pose,
                               const Vector6d& virtual_forces, Vector6d& actuator_forces,
                               double max_condition) noexcept {
  if (!virtual_forces.allFinite() || !pose.position.allFinite() ||
      !pose.rotation.coeffs().allFinite()) {
    return false;
  }
  const Matrix6d C = lengthJacobian(actuators, pose).transpose();
  const Vector6d D = lengthJacobian(sensors, pose).transpose() * virtual_forces;
  if (!C.allFinite() || !D.allFinite()) return false;
  const Eigen::JacobiSVD<Matrix6d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d& s = svd.singularValues();
  if (!(s(5) > 0) || !(s(0) / s(5) <= max_condition)) return false;
  const Vector6d f = svd.solve(D);
  if (!f.allFinite()) return false;
  actuator_forces = f;
  return true;
}

Vector6d wrenchFromLegForces(const LegSet& legs, const Pose& pose, const Vector6d& forces) {
  const Eigen::Matrix3d R = pose.R();
  Vector6d w = Vector6d::Zero();
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d top = R * legs.platform[n] + pose.position;  // on the line of action
    const Eigen::Vector3d u = (top - legs.base[n]).normalized();
    w.head<3>() += forces(n) * u;
    w.tail<3>() += forces(n) * top.cross(u);
  }
  return w;
}

}  // namespace hexapod
