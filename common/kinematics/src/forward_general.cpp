// Numeric forward kinematics for any sensor layout: Gauss-Newton / Levenberg-Marquardt from a
// reference, and the global start-up solve (design point 4, docs/kinematics.md). See
// docs/kinematics.md.
#include "hexapod/kinematics/forward.hpp"
#include "solver_detail.hpp"

#include <cmath>
#include <limits>

namespace hexapod {

bool WorkspaceBox::contains(const Pose& p) const {
  const Eigen::Vector3d d = (p.position - home.position).cwiseAbs();
  if (!(d.array() <= translation_half_range.array()).all()) return false;
  return detail::quaternionAngle(p.rotation.normalized(), home.rotation.normalized()) <=
         max_rotation;
}

Pose nominalHome(const LegSet& legs, const Vector6d& lengths) {
  Eigen::Vector3d cb = Eigen::Vector3d::Zero(), cp = Eigen::Vector3d::Zero();
  for (int n = 0; n < 6; ++n) {
    cb += legs.base[n] / 6.0;
    cp += legs.platform[n] / 6.0;
  }
  Pose home;
  home.position << cb.x() - cp.x(), cb.y() - cp.y(), 0.0;
  // sum |d_n + z e3|^2 = sum l^2, d_n = a_n + (px, py, 0) - b_n
  double sdz = 0, sd2 = 0;
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d dn = legs.platform[n] + home.position - legs.base[n];
    sdz += dn.z();
    sd2 += dn.squaredNorm();
  }
  const double sl2 = lengths.allFinite() ? lengths.squaredNorm() : 0.0;
  const double disc = sdz * sdz - 6.0 * (sd2 - sl2);
  double z = disc > 0 ? (-sdz + std::sqrt(disc)) / 6.0 : -sdz / 6.0;
  if (!std::isfinite(z)) z = 0;
  home.position.z() = std::max(z, 0.0);
  return home;
}

WorkspaceBox defaultWorkspace(const LegSet& legs, const Vector6d& lengths) {
  WorkspaceBox ws;
  ws.home = nominalHome(legs, lengths);
  const double mean = lengths.allFinite() ? std::max(lengths.cwiseAbs().mean(), 1e-3) : 1.0;
  ws.translation_half_range = Eigen::Vector3d::Constant(0.35 * mean);
  ws.max_rotation = 0.35;
  return ws;
}

const char* toString(FkError e) noexcept {
  switch (e) {
    case FkError::None:
      return "";
    case FkError::NotFinite:
      return "lengths or reference pose not finite";
    case FkError::NotPositive:
      return "lengths must be finite and positive";
    case FkError::NoSolutionNearReference:
      return "no solution near the reference: residual stays above the tolerance";
    case FkError::NoRealSolution:
      return "no real solution: the lengths are inconsistent with the geometry (negative squares "
             "in the closed form)";
    case FkError::NoCandidateReaches:
      return "no real solution: no closed-form candidate reaches the lengths";
    case FkError::NoneAboveBase:
      return "no solution with the platform above the base";
    case FkError::NoneInStartupWorkspace:
      return "no solution with the platform above the base inside the start-up workspace";
    case FkError::NoneInsideWorkspace:
      return "no solution inside the workspace (found only outside it, 189 starts)";
    case FkError::Ambiguous:
      return "ambiguous: distinct poses inside the workspace fit the lengths";
  }
  return "unknown forward-kinematics error";
}

struct GeneralForwardKinematics::Impl {
  detail::LegMatrices legs;
  explicit Impl(const LegSet& l) : legs(l) {}
};

GeneralForwardKinematics::GeneralForwardKinematics(const LegSet& legs,
                                                   const WorkspaceBox& workspace)
    : legs_((checkLegSet(legs, "sensor geometry"), legs)), workspace_(workspace) {
  impl_ = std::make_shared<const Impl>(legs_);
}

namespace {
double acceptTolerance(const Vector6d& lengths) {
  return 1e-9 * std::max(lengths.cwiseAbs().mean(), 1e-3);
}
}  // namespace

FkResult GeneralForwardKinematics::track(const Vector6d& lengths, const Pose& reference,
                                         bool compute_condition) const {
  FkResult res;
  if (!lengths.allFinite() || !reference.position.allFinite() ||
      !reference.rotation.coeffs().allFinite() || !(reference.rotation.norm() > 0)) {
    res.error = FkError::NotFinite;
    return res;
  }
  Pose p = reference.canonical();
  Matrix6d J;
  const detail::PolishStats st = detail::polish(impl_->legs, lengths, p, 50, &J);
  res.solutions.push_back({p, st.residual});
  if (!(st.residual <= acceptTolerance(lengths))) {
    res.error = FkError::NoSolutionNearReference;  // the residual is solutions[0].residual
    return res;
  }
  res.selected = 0;
  if (compute_condition) {
    const ConditionBound b = conditionBound(J);  // J of the returned pose, from the polish
    res.condition = b.condition;
    res.inverse_norm = b.inverse_norm;
  }
  return res;
}

FkResult GeneralForwardKinematics::solveGlobal(const Vector6d& lengths) const {
  FkResult res;
  if (!lengths.allFinite() || !(lengths.minCoeff() > 0)) {
    res.error = FkError::NotPositive;
    return res;
  }
  const detail::LegMatrices& legs = impl_->legs;
  const double tol = acceptTolerance(lengths);
  const double same = 1e-7 * legs.scale;
  const Pose home = workspace_.home.canonical();
  const Eigen::Vector3d h = 0.5 * workspace_.translation_half_range;
  const double a = 0.5 * workspace_.max_rotation;
  const Eigen::Vector3d rots[] = {Eigen::Vector3d::Zero(),       a * Eigen::Vector3d::UnitX(),
                                  -a * Eigen::Vector3d::UnitX(), a * Eigen::Vector3d::UnitY(),
                                  -a * Eigen::Vector3d::UnitY(), a * Eigen::Vector3d::UnitZ(),
                                  -a * Eigen::Vector3d::UnitZ()};
  // Every distinct converged pose (a general layout can have more than kMaxFkSolutions); the
  // result keeps those inside the workspace first. Start-up only, but allocation-free anyway.
  constexpr int kStarts = 7 * 27;
  std::array<FkSolution, kStarts> found;
  std::array<bool, kStarts> inside{};
  int n_found = 0;
  for (const auto& rv : rots) {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          Vector6d d;
          d << i * h.x(), j * h.y(), k * h.z(), rv;
          Pose p = retract(home, d);
          const detail::PolishStats st = detail::polish(legs, lengths, p, 60);
          if (!(st.residual <= tol)) continue;
          bool dup = false;
          for (int f = 0; f < n_found; ++f) {
            dup = dup || detail::poseDistance(found[static_cast<std::size_t>(f)].pose, p,
                                              legs.scale) < same;
          }
          if (dup) continue;
          found[static_cast<std::size_t>(n_found)] = {p, st.residual};
          inside[static_cast<std::size_t>(n_found++)] = workspace_.contains(p);
        }
      }
    }
  }
  int n_inside = 0;
  for (int pass = 0; pass < 2; ++pass) {  // inside first, then outside, in the order found
    for (int f = 0; f < n_found; ++f) {
      if (inside[static_cast<std::size_t>(f)] != (pass == 0)) continue;
      if (pass == 0) ++n_inside;
      res.solutions.push_back(found[static_cast<std::size_t>(f)]);
    }
  }
  if (n_inside == 0) {
    res.error = FkError::NoneInsideWorkspace;
    return res;
  }
  if (n_inside > 1) {
    res.error = FkError::Ambiguous;  // the n_inside >= 2 poses are solutions[0..]
    return res;
  }
  res.selected = 0;
  const ConditionBound b = conditionBound(lengthJacobian(legs_, res.pose()));
  res.condition = b.condition;
  res.inverse_norm = b.inverse_norm;
  return res;
}

ForwardKinematics::ForwardKinematics(const SensorGeometry& geometry, const WorkspaceBox& workspace)
    : geometry_(geometry), general_(geometry.legs, workspace) {
  if (geometry.layout == SensorLayout::Similar) similar_.emplace(geometry, workspace);
}

FkResult ForwardKinematics::solve(const Vector6d& lengths, const std::optional<Pose>& near,
                                  bool compute_condition) const {
  if (similar_) {
    if (near) return similar_->track(lengths, *near, compute_condition);
    return similar_->solve(lengths, std::nullopt, compute_condition);
  }
  if (near) return general_.track(lengths, *near, compute_condition);
  return general_.solveGlobal(lengths);
}

}  // namespace hexapod
