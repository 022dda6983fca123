#pragma once
// Joint angles over a move (design paper section 3.2, its Figure 6 and eqs. 2-3).
#include "hexapod/design/model.hpp"

namespace hexapod::design {

/// The angle between two sides l0 and lf of a triangle whose third side is d (rad), by the
/// law of cosines done right: acos((lf^2 + l0^2 - d^2) / (2 lf l0)). (The paper's eq. 2
/// lacks the division by 2 lf l0.) The cosine is clamped to [-1, 1]; accurate to ~1e-8 rad
/// for small angles (acos near 1), which is plenty for joint limits.
double lawOfCosinesAngle(double l0, double lf, double d);

/// Joint angles of one leg set for a move from `from` to `to` (rad, per leg):
/// - base_swing: how far each leg turns in its base joint, the paper's alpha: the angle
///   between the leg at `from` and at `to` seen from the (fixed) base joint, from the leg
///   lengths and the distance D the platform joint moved (eq. 3).
/// - platform_swing: the same seen from the platform joint, in the platform frame (the
///   base joint's motion relative to the platform).
/// - base_from_axis / platform_from_axis: at `to`, the angle between the leg and each
///   joint's mounting axis (what a joint's angle limit applies to).
struct JointAngles {
  Vector6d base_swing = Vector6d::Zero();
  Vector6d platform_swing = Vector6d::Zero();
  Vector6d base_from_axis = Vector6d::Zero();
  Vector6d platform_from_axis = Vector6d::Zero();
};
JointAngles jointAngles(const LegSetModel& set, const Pose& from, const Pose& to);

/// Angle between two vectors (rad), accurate at all angles (atan2 of |a x b| and a . b).
double vectorAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace hexapod::design
