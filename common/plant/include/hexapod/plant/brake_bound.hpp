#pragma once
// The model's bound of how far the payload moves when one drive fails before the brakes bite
// (docs/actuator_faults.md, "The excursion before the brakes bite"). Plain math on the plant's
// parameters: the unit test of actuator_io's loop and `hexapod-bench faults` both hold their
// measured excursion against it.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/plant/plant.hpp"

namespace hexapod::plant {

struct BrakeBound {
  double motor_m = 0;        ///< the motor side's largest move off the spring, dF/k (1 - cos w t)
  double translation_m = 0;  ///< of the platform origin, about the pose at the fault
  double rotation_rad = 0;   ///< rotation angle, about the pose at the fault
};

/// The change of the force the drive of one leg delivers when `kind` strikes it while it
/// delivers `drive_force_n`: dead f, partial f (1 - gain), saturated clamp(value) - f (the
/// simulator clamps the fixed force to +-force_limit). Throws std::invalid_argument for a
/// non-finite input or ActuatorFault::None.
double faultForceChange(ActuatorFault kind, double value, double drive_force_n,
                        double force_limit_n);

/// The drive force on `leg` (0..5) changes by `force_change_n` at the fault and acts for
/// `fault_time_s` (the faulty cycles until the brake locks the motor; the model's brake bites
/// at once) while the platform moves at `twist` ([v; w], base frame). The motor (reflected mass
/// m_r on the series spring k, the payload's side held over that short time) moves by at most
/// |dF|/k (1 - cos(w t)), w = sqrt(k / m_r) (damping and friction only reduce it; beyond
/// w t = pi the full 2 |dF|/k). Locked there, the leg's spring carries its load again only when
/// the payload has followed by that length: the pose moves by J_a^-1 e_leg delta, and the
/// payload's modes on the springs (tens of Hz) overshoot that step at most twice. Plus the
/// motion at the fault's speed during the fault time. Throws std::invalid_argument for a leg
/// outside 0..5, a negative or non-finite time, or a singular pose.
BrakeBound brakeBound(const ActuatorParams& actuator, const LegSet& actuators, const Pose& at_fault,
                      int leg, double force_change_n, const Vector6d& twist, double fault_time_s);

}  // namespace hexapod::plant
