#pragma once
// Resolution (design paper section 3.1): leg-length changes for small platform steps (the
// paper's Table 1), and the reverse: platform motion from one leg resolution step.
#include "hexapod/design/model.hpp"

namespace hexapod::design {

/// The paper's Table 1 by exact inverse kinematics: column i = leg lengths after the single
/// signed step steps(i) along motion axis i (applyMotion from `home`, rotations about the
/// pivot) minus the home lengths; row n = leg n. m.
Matrix6d resolutionTable(const LegSet& legs, const Pose& home, const Eigen::Vector3d& pivot,
                         const Vector6d& steps);

/// Platform resolution at a pose for a leg (sensor or actuator) resolution r (m), from the
/// inverse of motionJacobian (rotations about the pivot). Per motion axis k:
///  worst_case(k) = r * sum_n |J^-1(k, n)|   (every leg off by up to one step, worst signs)
///  one_sigma(k)  = r * sqrt(sum_n J^-1(k, n)^2)  (independent leg errors of 1-sigma r)
/// Units m, m, m, rad, rad, rad. Where the legs are singular (cond > singular_condition)
/// both are +inf and `singular` is set.
struct PlatformResolution {
  double condition = 0;  ///< cond(motionJacobian)
  bool singular = false;
  Vector6d worst_case = Vector6d::Zero();
  Vector6d one_sigma = Vector6d::Zero();
};
PlatformResolution platformResolution(const LegSet& legs, const Pose& pose,
                                      const Eigen::Vector3d& pivot, double leg_resolution,
                                      double singular_condition = 1e10);

}  // namespace hexapod::design
