#include "hexapod/kinematics/statics.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hexapod {

Eigen::Vector3d gravityAtElevation(double elevation, double g0) {
  // Base Z is the optical axis, the elevation axis is base X: pointing at the zenith the
  // optical axis is vertical (g along -Z), at the horizon base Y points up (g along -Y).
  return Eigen::Vector3d(0.0, -g0 * std::cos(elevation), -g0 * std::sin(elevation));
}

Vector6d legForcesHoldingPayload(const LegSet& legs, const Pose& pose, const Payload& payload,
                                 const Eigen::Vector3d& gravity_base) {
  const Matrix6d J = lengthJacobian(legs, pose);
  const double cond = conditionNumber(J);
  if (!std::isfinite(cond) || cond > 1e12) {
    std::ostringstream os;
    os << "legForcesHoldingPayload: the legs are singular at this pose (condition number " << cond
       << ")";
    throw KinematicsError(os.str());
  }
  // Gravity wrench on the platform, [force; moment about the platform origin P], the same
  // reference point as J^T (lengthJacobian's rotation columns are (R a_n) x u_n).
  const Eigen::Vector3d force = payload.mass * gravity_base;
  Vector6d gravity_wrench;
  gravity_wrench.head<3>() = force;
  gravity_wrench.tail<3>() = (pose.R() * payload.com_platform).cross(force);
  // The legs balance it: J^T f + gravity_wrench = 0.
  return J.transpose().fullPivLu().solve(-gravity_wrench);
}

double seriesStiffness(std::initializer_list<double> k) {
  if (k.size() == 0) throw std::invalid_argument("seriesStiffness: no stiffness given");
  double compliance = 0;
  for (const double ki : k) {
    if (!(ki > 0)) {
      std::ostringstream os;
      os << "seriesStiffness: every stiffness must be > 0 N/m, got " << ki;
      throw std::invalid_argument(os.str());
    }
    compliance += 1.0 / ki;  // an infinitely stiff element adds nothing
  }
  return 1.0 / compliance;
}

Matrix6d cartesianStiffness(const LegSet& legs, const Pose& pose, const Vector6d& leg_stiffness) {
  const Matrix6d J = lengthJacobian(legs, pose);
  return J.transpose() * leg_stiffness.asDiagonal() * J;
}

}  // namespace hexapod
