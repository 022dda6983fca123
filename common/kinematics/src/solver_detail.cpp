#include "solver_detail.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace hexapod::detail {

LegMatrices::LegMatrices(const LegSet& legs) {
  double s2 = 0;
  for (int n = 0; n < 6; ++n) {
    base.col(n) = legs.base[n];
    platform.col(n) = legs.platform[n];
    s2 += legs.platform[n].squaredNorm() + legs.base[n].squaredNorm();
  }
  scale = std::max(std::sqrt(s2 / 12.0), 1e-3);
}

void residualJacobian(const LegMatrices& legs, const Pose& pose, const Vector6d& measured,
                      Vector6d& r, Matrix6d* J) {
  const Eigen::Matrix3d R = pose.rotation.toRotationMatrix();
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d ra = R * legs.platform.col(n);
    const Eigen::Vector3d v = ra + pose.position - legs.base.col(n);
    const double len = v.norm();
    r(n) = len - measured(n);
    if (J) {
      const Eigen::Vector3d u = len > 1e-300 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::Zero();
      J->block<1, 3>(n, 0) = u.transpose();
      J->block<1, 3>(n, 3) = ra.cross(u).transpose();
    }
  }
}

PolishStats polish(const LegMatrices& legs, const Vector6d& measured, Pose& pose,
                   int max_iterations, Matrix6d* J_out) {
  PolishStats st;
  Vector6d r;
  Matrix6d J;
  residualJacobian(legs, pose, measured, r, &J);
  if (!r.allFinite()) {
    st.residual = std::numeric_limits<double>::infinity();
    if (J_out) *J_out = J;
    return st;
  }
  double cost = r.squaredNorm();
  const double tiny_step = 1e-10 * legs.scale;
  Vector6d rt;
  Matrix6d Jt;
  // Takes the step if it lowers the cost.
  auto tryStep = [&](const Vector6d& delta) {
    const Pose trial = retract(pose, delta);
    residualJacobian(legs, trial, measured, rt, &Jt);
    const double ct = rt.squaredNorm();
    if (!(ct < cost)) return false;
    pose = trial;
    r = rt;
    J = Jt;
    cost = ct;
    return true;
  };
  for (; st.iterations < max_iterations && cost > 0; ++st.iterations) {
    // Gauss-Newton step.
    const Eigen::PartialPivLU<Matrix6d> lu(J);
    Vector6d delta = lu.solve(-r);
    double step = delta.allFinite()
                      ? delta.head<3>().norm() + legs.scale * delta.tail<3>().norm()
                      : std::numeric_limits<double>::infinity();
    bool accepted = false;
    if (std::isfinite(step)) {
      accepted = tryStep(delta);
      // A step this small is at rounding level: taken, what is left is ~step^2 (quadratic
      // convergence); refused, the pose is already as good as the arithmetic allows.
      if (step < tiny_step) {
        st.converged = true;
        if (accepted) ++st.iterations;
        break;
      }
    }
    if (accepted) continue;
    // Levenberg-Marquardt: damped normal equations, increasing damping.
    const Matrix6d JtJ = J.transpose() * J;
    const Vector6d g = J.transpose() * r;
    double lambda = 1e-9 * (JtJ.trace() / 6.0 + 1e-30);
    for (int k = 0; k < 8 && !accepted; ++k, lambda *= 100.0) {
      Matrix6d A = JtJ;
      A.diagonal().array() += lambda;
      delta = A.ldlt().solve(-g);
      if (delta.allFinite()) accepted = tryStep(delta);
    }
    if (!accepted) {  // no direction reduces the residual: a (possibly singular) minimum
      st.converged = true;
      break;
    }
  }
  st.residual = r.cwiseAbs().maxCoeff();
  pose = pose.canonical();  // same rotation: J unchanged
  if (J_out) *J_out = J;
  return st;
}

double quaternionAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond q = a * b.conjugate();
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

double poseDistance(const Pose& a, const Pose& b, double scale) {
  return (a.position - b.position).norm() + scale * quaternionAngle(a.rotation, b.rotation);
}

}  // namespace hexapod::detail
