#pragma once
// Inverse kinematics and the length Jacobian of a leg set.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

namespace hexapod {

/// Leg vectors L_n = R a_n + P - b_n (base frame), columns 0..5.
Eigen::Matrix<double, 3, 6> legVectors(const LegSet& legs, const Pose& pose);
/// Leg lengths |L_n| (m).
Vector6d legLengths(const LegSet& legs, const Pose& pose);
/// Unit vectors along the legs, from base joint to platform joint (columns).
Eigen::Matrix<double, 3, 6> legDirections(const LegSet& legs, const Pose& pose);

/// d lengths / d delta for the retract() parameterisation (delta = [dP; dtheta], base
/// frame, rotation about the platform origin). Row n = [u_n^T, ((R a_n) x u_n)^T].
/// Its transpose maps leg forces (along u_n, pushing the platform away from the base) to
/// the wrench on the platform: [force; moment about the platform origin P].
Matrix6d lengthJacobian(const LegSet& legs, const Pose& pose);

/// 2-norm condition number of a matrix (ratio of extreme singular values; inf if singular).
double conditionNumber(const Matrix6d& m);

/// What the 1 kHz path computes instead of conditionNumber() (an SVD, ~8 us): one LU and its
/// inverse. For a 6x6 matrix ||A||_2 <= ||A||_F <= sqrt(6) ||A||_2, so
///   conditionNumber(m) <= condition <= 6 conditionNumber(m)   and
///   ||m^-1||_2 <= inverse_norm <= sqrt(6) ||m^-1||_2.
/// Both are inf when m is singular (or not finite). The bound is tightest where it matters:
/// near a singularity one singular value dominates ||m^-1||_F and the ratio tends to
/// ||m||_F / ||m||_2 (<= sqrt(6)); the factor 6 is reached only by a perfectly round matrix.
struct ConditionBound {
  double condition = 0;     ///< ||m||_F ||m^-1||_F (unitless for a unitless m)
  double inverse_norm = 0;  ///< ||m^-1||_F
};
ConditionBound conditionBound(const Matrix6d& m);

}  // namespace hexapod
