#pragma once
// The wrench equivalence of seed 000 section 3.4, done right (design point 5, docs/kinematics.md):
// moments are taken about a point on each line of action, so sensor moments do not vanish.
#include "hexapod/kinematics/inverse.hpp"

namespace hexapod {

/// Solves C F_a = D: real actuator forces (along each actuator, + pushes the platform away
/// from the base) whose force and moment on the platform equal those of the virtual forces
/// along the sensors. Equivalent to J_a^T F_a = J_s^T F_v. Returns false (out untouched) when
/// the actuator Jacobian's condition number exceeds max_condition or the result is not finite.
/// Allocates nothing; safe inside a control loop.
bool actuatorForcesFromVirtual(const LegSet& actuators, const LegSet& sensors, const Pose& pose,
                               const Vector6d& virtual_forces, Vector6d& actuator_forces,
                               double max_condition = 1e6) noexcept;

/// Wrench [force; moment about the base origin] on the platform from forces along legs.
Vector6d wrenchFromLegForces(const LegSet& legs, const Pose& pose, const Vector6d& forces);

}  // namespace hexapod
