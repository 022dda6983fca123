// The paper's closed form for the 'similar' sensor layout (seed 000 sections 3.2-3.3), with
// the rotation by quaternion branches (design points 1-3, docs/kinematics.md). See
// docs/kinematics.md.
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/validate.hpp"
#include "solver_detail.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace hexapod {

namespace {
// Squares below -kClampTol are a branch without a real solution; above, clamped to 0 and
// left to the polish (noise and rounding make true zeros slightly negative).
constexpr double kClampTol = 1e-3;
}  // namespace

struct SimilarForwardKinematics::Impl {
  detail::LegMatrices legs;
  double mu = 0;
  Matrix6d M;       // W = M d (Q factored once, column-scaled by the joint radius)
  Vector6d offset;  // (1 + mu^2) |B_n|^2
  double mean_length_hint = 1;
  std::optional<WorkspaceBox> startup;
  // Candidates closer than this are branches meeting at a singularity: rounding of W (~cond(Q)
  // eps) splits a double root by ~sqrt(cond(Q) eps); 10x that, at least 1e-6, times s.
  double near_branch = 1e-6;
  explicit Impl(const SensorGeometry& g) : legs(g.legs), mu(g.mu) {}
};

SimilarForwardKinematics::SimilarForwardKinematics(const SensorGeometry& geometry)
    : geometry_(geometry) {
  validateSimilarGeometry(geometry);
  q_condition_ = similarQCondition(geometry.mu, geometry.legs.base);
  auto impl = std::make_shared<Impl>(geometry);
  double r2 = 0;
  for (const auto& b : geometry.legs.base) r2 += b.head<2>().squaredNorm();
  const double r = std::sqrt(r2 / 6.0);
  const double mu = geometry.mu;
  Matrix6d Qs;
  for (int n = 0; n < 6; ++n) {
    const double x = geometry.legs.base[n].x(), y = geometry.legs.base[n].y();
    const double xs = x / r, ys = y / r;
    Qs.row(n) << 1.0, 2 * xs, 2 * ys, -2 * mu * xs * xs, -2 * mu * xs * ys, -2 * mu * ys * ys;
    impl->offset(n) = (1 + mu * mu) * (x * x + y * y);
  }
  Vector6d S;
  S << 1.0, 1.0 / r, 1.0 / r, 1.0 / (r * r), 1.0 / (r * r), 1.0 / (r * r);
  impl->M = S.asDiagonal() * Qs.inverse();  // Q = Qs diag(S), so W = diag(S) Qs^-1 d
  impl->near_branch =
      impl->legs.scale *
      std::max(1e-6, 10.0 * std::sqrt(q_condition_ * std::numeric_limits<double>::epsilon()));
  impl_ = impl;
}

SimilarForwardKinematics::SimilarForwardKinematics(const SensorGeometry& geometry,
                                                   const WorkspaceBox& startup)
    : SimilarForwardKinematics(geometry) {
  auto impl = std::make_shared<Impl>(*impl_);
  impl->startup = startup;
  impl_ = impl;
}

int SimilarForwardKinematics::candidates(const Vector6d& lengths, std::array<Pose, 8>& out) const {
  const Impl& im = *impl_;
  if (!lengths.allFinite()) return 0;
  const Vector6d d = lengths.cwiseAbs2() - im.offset;
  const Vector6d W = im.M * d;
  // Quaternion squares: y^2+z^2 = a, x^2+z^2 = b, xy = c (design point 2, docs/kinematics.md).
  const double a = 0.5 * (1.0 - W(3));
  const double b = 0.5 * (1.0 - W(5));
  const double c = 0.25 * W(4);
  const double e = b - a;  // x^2 - y^2
  const double s = std::hypot(e, 2.0 * c);
  double X, Y;
  if (e >= 0) {
    X = 0.5 * (e + s);
    Y = X > 0 ? c * c / X : 0.0;
  } else {
    Y = 0.5 * (s - e);
    X = Y > 0 ? c * c / Y : 0.0;
  }
  double Z = 0.5 * ((a - Y) + (b - X));
  double Wq = 1.0 - X - Y - Z;
  if (!(Z >= -kClampTol) || !(Wq >= -kClampTol) || !(X <= 1 + kClampTol) || !(Y <= 1 + kClampTol)) {
    return 0;
  }
  Z = std::max(Z, 0.0);
  Wq = std::max(Wq, 0.0);
  const double norm = std::sqrt(X + Y + Z + Wq);
  const double qw = std::sqrt(Wq) / norm, qx = std::sqrt(X) / norm, qy = std::sqrt(Y) / norm,
               qz = std::sqrt(Z) / norm;
  const double sc = c >= 0 ? 1.0 : -1.0;
  const double W1 = W(0);
  int count = 0;
  for (int sx = 1; sx >= -1; sx -= 2) {
    if (sx < 0 && ((qx == 0 && qy == 0) || qw == 0)) continue;
    for (int sz = 1; sz >= -1; sz -= 2) {
      if (sz < 0 && qz == 0) continue;
      const Eigen::Quaterniond q(qw, sx * qx, sx * sc * qy, sz * qz);
      const Eigen::Matrix3d R = q.toRotationMatrix();
      // Eqs. 26-31: U.P = W2, V.P = W3, |P|^2 = W1; line P0 + t n, n = U x V.
      const Eigen::Vector3d U = im.mu * R.col(0) - Eigen::Vector3d::UnitX();
      const Eigen::Vector3d V = im.mu * R.col(1) - Eigen::Vector3d::UnitY();
      const Eigen::Vector3d nv = U.cross(V);
      const double nn = nv.squaredNorm();
      if (!(nn > 1e-24)) continue;
      const Eigen::Vector3d P0 = (W(1) * V.cross(nv) + W(2) * nv.cross(U)) / nn;
      double h = W1 - P0.squaredNorm();
      if (!(h >= -kClampTol * std::abs(W1))) continue;
      h = std::max(h, 0.0);
      const double t = std::sqrt(h / nn);
      for (int st = 1; st >= -1; st -= 2) {
        if (st < 0 && t == 0) continue;
        Pose p;
        p.rotation = q;
        p.position = P0 + (st * t) * nv;
        if (!p.position.allFinite()) continue;
        out[static_cast<std::size_t>(count++)] = p;
      }
    }
  }
  return count;
}

namespace {

double meanLength(const Vector6d& l) { return std::max(l.cwiseAbs().mean(), 1e-3); }

bool aboveBase(const detail::LegMatrices& legs, const Pose& p) {
  const double base_top = legs.base.row(2).maxCoeff();
  const Eigen::Matrix3d R = p.rotation.toRotationMatrix();
  for (int n = 0; n < 6; ++n) {
    if (!((R * legs.platform.col(n) + p.position).z() > base_top)) return false;
  }
  return true;
}

// cond(J) at the selected pose, and at the midpoint between it and every other candidate
// closer than `near_branch`: two solutions that close straddle a singularity (branches of the
// closed form meet only where J is singular), which the selected pose itself, ~sqrt(error of
// W) away from it even after the polish, shows only as cond ~1e7-1e8. The figure is the
// conditionBound() upper bound (no SVD on the 1 kHz path).
// `pair_with` is the selected candidate as the other candidates are (raw or polished): raw
// branches are exact sign flips of each other, so their midpoint lies on the singular set.
void selectedCondition(const LegSet& legs, const detail::LegMatrices& lm, FkResult& r,
                       double near_branch, const Pose& pair_with, const Matrix6d* J_selected) {
  const Pose& sel = pair_with;
  const ConditionBound b =
      conditionBound(J_selected ? *J_selected : lengthJacobian(legs, r.pose()));
  double c = b.condition;
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    if (static_cast<int>(i) == r.selected) continue;
    const Pose& o = r.solutions[i].pose;
    if (!((o.position - sel.position).norm() < near_branch)) continue;  // cheap lower bound first
    if (!(detail::poseDistance(o, sel, lm.scale) < near_branch)) continue;
    Pose mid;
    mid.position = 0.5 * (sel.position + o.position);
    Eigen::Vector4d q = o.rotation.coeffs();
    if (q.dot(sel.rotation.coeffs()) < 0) q = -q;
    mid.rotation.coeffs() = (0.5 * (q + sel.rotation.coeffs())).normalized();
    c = std::max(c, conditionBound(lengthJacobian(legs, mid)).condition);
  }
  r.condition = c;
  r.inverse_norm = b.inverse_norm;
}

}  // namespace

FkResult SimilarForwardKinematics::solve(const Vector6d& lengths, const std::optional<Pose>& near,
                                         bool compute_condition) const {
  const Impl& im = *impl_;
  FkResult res;
  std::array<Pose, 8> cand;
  const int nc = candidates(lengths, cand);
  const double tol = 1e-6 * meanLength(lengths);
  const double same = 1e-9 * im.legs.scale;
  for (int i = 0; i < nc; ++i) {
    Pose p = cand[static_cast<std::size_t>(i)];
    const detail::PolishStats st = detail::polish(im.legs, lengths, p, 30);
    if (!(st.residual <= tol) || !p.position.allFinite()) continue;
    bool dup = false;
    for (const auto& s : res.solutions)
      dup = dup || detail::poseDistance(s.pose, p, im.legs.scale) < same;
    if (!dup) res.solutions.push_back({p, st.residual});
  }
  if (res.solutions.empty()) {
    res.error = nc == 0 ? FkError::NoRealSolution : FkError::NoCandidateReaches;
    return res;
  }
  double best = std::numeric_limits<double>::infinity();
  if (near) {
    const Pose ref = near->canonical();
    for (std::size_t i = 0; i < res.solutions.size(); ++i) {
      const double dist = detail::poseDistance(res.solutions[i].pose, ref, im.legs.scale);
      if (dist < best) {
        best = dist;
        res.selected = static_cast<int>(i);
      }
    }
  } else {
    const Pose home =
        im.startup ? im.startup->home.canonical() : nominalHome(geometry_.legs, lengths);
    for (std::size_t i = 0; i < res.solutions.size(); ++i) {
      const Pose& p = res.solutions[i].pose;
      if (!aboveBase(im.legs, p)) continue;
      if (im.startup && !im.startup->contains(p)) continue;
      const double dist = detail::poseDistance(p, home, im.legs.scale);
      if (dist < best) {
        best = dist;
        res.selected = static_cast<int>(i);
      }
    }
    if (res.selected < 0) {
      res.error = im.startup ? FkError::NoneInStartupWorkspace : FkError::NoneAboveBase;
      return res;
    }
  }
  if (compute_condition)
    selectedCondition(geometry_.legs, im.legs, res, im.near_branch, res.pose(), nullptr);
  return res;
}

FkResult SimilarForwardKinematics::track(const Vector6d& lengths, const Pose& near,
                                         bool compute_condition) const {
  const Impl& im = *impl_;
  FkResult res;
  std::array<Pose, 8> cand;
  const int nc = candidates(lengths, cand);
  if (nc == 0) {
    res.error = FkError::NoRealSolution;
    return res;
  }
  const Pose ref = near.canonical();
  int sel = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nc; ++i) {
    // |dP| alone bounds the distance from below: the angle (an atan2) only when it can win.
    const Pose& c = cand[static_cast<std::size_t>(i)];
    if (!((c.position - ref.position).norm() < best)) continue;
    const double dist = detail::poseDistance(c, ref, im.legs.scale);
    if (dist < best) {
      best = dist;
      sel = i;
    }
  }
  res.solutions.resize(static_cast<std::size_t>(nc));
  Matrix6d J;
  // candidates() writes the two positions of one rotation next to each other: R a_n once.
  Eigen::Matrix<double, 3, 6> RA;
  const Eigen::Quaterniond* ra_of = nullptr;
  for (int i = 0; i < nc; ++i) {
    auto& s = res.solutions[static_cast<std::size_t>(i)];
    s.pose = cand[static_cast<std::size_t>(i)];
    if (i == sel) {
      s.residual = detail::polish(im.legs, lengths, s.pose, 30, &J).residual;
    } else {
      const Eigen::Quaterniond& q = cand[static_cast<std::size_t>(i)].rotation;
      if (ra_of == nullptr || !(ra_of->coeffs() == q.coeffs())) {
        RA.noalias() = q.toRotationMatrix() * im.legs.platform;
        ra_of = &q;
      }
      const Eigen::Matrix<double, 3, 6> L = (RA - im.legs.base).colwise() + s.pose.position;
      s.residual = (L.colwise().norm().transpose() - lengths).cwiseAbs().maxCoeff();
      s.pose = s.pose.canonical();
    }
  }
  const auto& chosen = res.solutions[static_cast<std::size_t>(sel)];
  if (!(chosen.residual <= 1e-6 * meanLength(lengths))) {
    res.error = FkError::NoSolutionNearReference;
    return res;
  }
  res.selected = sel;
  if (compute_condition) {
    selectedCondition(geometry_.legs, im.legs, res, im.near_branch,
                      cand[static_cast<std::size_t>(sel)].canonical(), &J);
  }
  return res;
}

}  // namespace hexapod
