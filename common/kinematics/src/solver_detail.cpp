#include "solver_detail.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <utility>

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

namespace {

// Column K of the elimination; K a template argument so every loop has fixed bounds and is
// unrolled (the point of Lu6: a generic loop over K costs as much as Eigen's kernel).
template <int K>
inline bool luColumn(double (&a)[6][6], int (&perm)[6]) noexcept {
  if constexpr (K == 6) {
    return true;
  } else {
    int piv = K;
    double best = std::abs(a[K][K]);
#pragma GCC unroll 6
    for (int i = K + 1; i < 6; ++i) {
      const double v = std::abs(a[i][K]);
      if (v > best) {
        best = v;
        piv = i;
      }
    }
    if (!(best > 0) || !(best < std::numeric_limits<double>::infinity())) return false;
    if (piv != K) {
#pragma GCC unroll 6
      for (int j = 0; j < 6; ++j) std::swap(a[K][j], a[piv][j]);
      std::swap(perm[K], perm[piv]);
    }
    const double inv = 1.0 / a[K][K];
#pragma GCC unroll 6
    for (int i = K + 1; i < 6; ++i) {
      const double f = a[i][K] * inv;
      a[i][K] = f;
#pragma GCC unroll 6
      for (int j = K + 1; j < 6; ++j) a[i][j] -= f * a[K][j];
    }
    return luColumn<K + 1>(a, perm);
  }
}

}  // namespace

Lu6::Lu6(const Matrix6d& m) noexcept {
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    perm_[i] = i;
#pragma GCC unroll 6
    for (int j = 0; j < 6; ++j) a_[i][j] = m(i, j);
  }
  ok_ = luColumn<0>(a_, perm_);
}

Vector6d Lu6::solve(const Vector6d& b) const noexcept {
  Vector6d y;
  if (!ok_) {
    y.setConstant(std::numeric_limits<double>::quiet_NaN());
    return y;
  }
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    double v = b(perm_[i]);
#pragma GCC unroll 6
    for (int j = 0; j < i; ++j) v -= a_[i][j] * y(j);
    y(i) = v;
  }
#pragma GCC unroll 6
  for (int i = 5; i >= 0; --i) {
    double v = y(i);
#pragma GCC unroll 6
    for (int j = i + 1; j < 6; ++j) v -= a_[i][j] * y(j);
    y(i) = v / a_[i][i];
  }
  return y;
}

double Lu6::inverseFrobeniusNorm() const noexcept {
  if (!ok_) return std::numeric_limits<double>::infinity();
  // ||A^-1||_F = ||U^-1 L^-1||_F (the row permutation does not change it): L^-1 by forward
  // substitution (unit lower triangular), then U^-1 on it column by column.
  double x[6][6] = {};
#pragma GCC unroll 6
  for (int c = 0; c < 6; ++c) {
    x[c][c] = 1;
#pragma GCC unroll 6
    for (int i = c + 1; i < 6; ++i) {
      double v = 0;
#pragma GCC unroll 6
      for (int j = c; j < i; ++j) v -= a_[i][j] * x[j][c];
      x[i][c] = v;
    }
  }
  double s = 0;
#pragma GCC unroll 6
  for (int c = 0; c < 6; ++c) {
#pragma GCC unroll 6
    for (int i = 5; i >= 0; --i) {
      double v = x[i][c];
#pragma GCC unroll 6
      for (int j = i + 1; j < 6; ++j) v -= a_[i][j] * x[j][c];
      x[i][c] = v / a_[i][i];
      s += x[i][c] * x[i][c];
    }
  }
  return std::sqrt(s);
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
  double prev_step = 0;  // the last accepted Gauss-Newton step (0: none just before)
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
    Vector6d delta = Lu6(J).solve(-r);
    double step = delta.allFinite() ? delta.head<3>().norm() + legs.scale * delta.tail<3>().norm()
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
      // Two Gauss-Newton steps in a row measure the quadratic rate C = step_k / step_(k-1)^2;
      // when the next step C step_k^2 would be below 1e-6 tiny_step (~1e-16 m, under the
      // rounding of the lengths) it cannot change the pose: stop without it. Tracking at
      // 1 kHz (steps ~20 um) converges here after two steps instead of three.
      if (accepted && prev_step > 0) {
        const double rate = step / (prev_step * prev_step);
        if (rate * step * step < 1e-6 * tiny_step) {
          st.converged = true;
          ++st.iterations;
          break;
        }
      }
      prev_step = accepted ? step : 0;
    }
    if (accepted) continue;
    prev_step = 0;  // an LM step breaks the Gauss-Newton sequence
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
