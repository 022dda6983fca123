#include "hexapod/plant/brake_bound.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod::plant {

double faultForceChange(ActuatorFault kind, double value, double drive_force_n,
                        double force_limit_n) {
  if (!std::isfinite(drive_force_n) || !std::isfinite(force_limit_n) || force_limit_n <= 0)
    throw std::invalid_argument("faultForceChange: drive force and force limit must be finite");
  switch (kind) {
    case ActuatorFault::Dead:
      return -drive_force_n;
    case ActuatorFault::Partial:
      if (!std::isfinite(value) || value < 0 || value > 1)
        throw std::invalid_argument("faultForceChange: a partial drive's gain must be 0..1, not " +
                                    std::to_string(value));
      return drive_force_n * (value - 1);
    case ActuatorFault::Saturated:
      if (std::isnan(value))
        throw std::invalid_argument("faultForceChange: a saturated drive's force is NaN");
      return std::clamp(value, -force_limit_n, force_limit_n) - drive_force_n;
    case ActuatorFault::None:
      break;
  }
  throw std::invalid_argument("faultForceChange: no actuator fault given");
}

BrakeBound brakeBound(const ActuatorParams& actuator, const LegSet& actuators, const Pose& at_fault,
                      int leg, double force_change_n, const Vector6d& twist, double fault_time_s) {
  if (leg < 0 || leg > 5)
    throw std::invalid_argument("brakeBound: leg " + std::to_string(leg) + " is not 0..5");
  if (!std::isfinite(fault_time_s) || fault_time_s < 0)
    throw std::invalid_argument("brakeBound: the fault time must be finite and >= 0");
  if (!std::isfinite(force_change_n) || !twist.allFinite())
    throw std::invalid_argument("brakeBound: force change and twist must be finite");
  const double k = actuator.stiffness;
  const double w = std::sqrt(k / actuator.reflected_mass);
  BrakeBound b;
  b.motor_m = std::abs(force_change_n) / k * (1 - std::cos(std::min(w * fault_time_s, M_PI)));
  const Eigen::PartialPivLU<Matrix6d> lu(lengthJacobian(actuators, at_fault));
  if (!(std::abs(lu.determinant()) > 0))
    throw std::invalid_argument("brakeBound: the actuator Jacobian is singular at the pose");
  const Vector6d col = lu.solve(Vector6d::Unit(leg));
  b.translation_m = 2 * col.head<3>().norm() * b.motor_m + twist.head<3>().norm() * fault_time_s;
  b.rotation_rad = 2 * col.tail<3>().norm() * b.motor_m + twist.tail<3>().norm() * fault_time_s;
  return b;
}

}  // namespace hexapod::plant
