// Numeric forward kinematics for any sensor layout: Gauss-Newton / Levenberg-Marquardt from a
// reference, and the global start-up solve (design point 4, docs/kinematics.md). See docs/kinematics.md.
#include "hexapod/kinematics/forward.hpp"
#include "solver_detail.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace hexapod {

bool WorkspaceBox::contains(const Pose& p) const {
  const Eigen::Vector3d d = (p.position - home.position).cwiseAbs();
  if (!(d.array() <= translation_half_range.array()).all()) return false;
  return detail::quaternionAngle(p.rotation.normalized(), home.rotation.normalized()) <= max_rotation;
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

GeneralForwardKinematics::GeneralForwardKinematics(const LegSet& legs, const WorkspaceBox& workspace)
    : legs_(legs), workspace_(workspace) {
  checkLegSet(legs, "sensor geometry");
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
    res.error = "lengths or reference pose not finite";
    return res;
  }
  const detail::LegMatrices legs(legs_);
  Pose p = reference.canonical();
  const detail::PolishStats st = detail::polish(legs, lengths, p, 50);
  res.solutions.push_back({p, st.residual});
  if (!(st.residual <= acceptTolerance(lengths))) {
    std::ostringstream os;
    os << "no solution near the reference: residual " << st.residual << " m after "
       << st.iterations << " iterations";
    res.error = os.str();
    return res;
  }
  res.selected = 0;
  if (compute_condition) res.condition = conditionNumber(lengthJacobian(legs_, p));
  return res;
}

FkResult GeneralForwardKinematics::solveGlobal(const Vector6d& lengths) const {
  FkResult res;
  if (!lengths.allFinite() || !(lengths.minCoeff() > 0)) {
    res.error = "lengths must be finite and positive";
    return res;
  }
  const detail::LegMatrices legs(legs_);
  const double tol = acceptTolerance(lengths);
  const double same = 1e-7 * legs.scale;
  const Pose home = workspace_.home.canonical();
  const Eigen::Vector3d h = 0.5 * workspace_.translation_half_range;
  const double a = 0.5 * workspace_.max_rotation;
  const Eigen::Vector3d rots[] = {Eigen::Vector3d::Zero(),  a * Eigen::Vector3d::UnitX(),
                                  -a * Eigen::Vector3d::UnitX(), a * Eigen::Vector3d::UnitY(),
                                  -a * Eigen::Vector3d::UnitY(), a * Eigen::Vector3d::UnitZ(),
                                  -a * Eigen::Vector3d::UnitZ()};
  std::vector<bool> inside;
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
          for (const auto& s : res.solutions) dup = dup || detail::poseDistance(s.pose, p, legs.scale) < same;
          if (dup) continue;
          res.solutions.push_back({p, st.residual});
          inside.push_back(workspace_.contains(p));
        }
      }
    }
  }
  int n_inside = 0;
  for (std::size_t i = 0; i < inside.size(); ++i) {
    if (inside[i]) {
      if (n_inside == 0) res.selected = static_cast<int>(i);
      ++n_inside;
    }
  }
  if (n_inside == 0) {
    std::ostringstream os;
    os << "no solution inside the workspace (" << res.solutions.size()
       << " found outside it from 189 starts)";
    res.error = os.str();
    res.selected = -1;
    return res;
  }
  if (n_inside > 1) {
    std::ostringstream os;
    os << "ambiguous: " << n_inside << " distinct poses inside the workspace fit the lengths";
    res.error = os.str();
    res.selected = -1;
    return res;
  }
  res.condition = conditionNumber(lengthJacobian(legs_, res.pose()));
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
