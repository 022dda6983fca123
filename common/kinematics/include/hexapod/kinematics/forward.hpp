#pragma once
// Forward kinematics of the sensor hexapod: pose from six sensor lengths.
// Owner: kinematics. See docs/kinematics.md (design points 1-4).
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

namespace hexapod {

/// The region a global (reference-free) solve searches and accepts poses in: the home pose
/// plus a box of translations (+- m, base axes) and a bound on the rotation angle from home.
struct WorkspaceBox {
  Pose home;
  Eigen::Vector3d translation_half_range = Eigen::Vector3d::Constant(0.2);  ///< m
  double max_rotation = 0.2;                                                ///< rad
  bool contains(const Pose& p) const;
};

/// Nominal home for a set of measured lengths (used when nothing better is known): R = I,
/// platform joint centroid over the base joint centroid (x, y), height z the larger root of
/// sum_n |a_n + P - b_n|^2 = sum_n l_n^2 (rms leg length matches; z >= 0).
Pose nominalHome(const LegSet& legs, const Vector6d& lengths);
/// Default start-up workspace: nominalHome(), +-0.35 x the mean measured length in x, y, z,
/// rotations up to 0.35 rad (20 deg) from home.
WorkspaceBox defaultWorkspace(const LegSet& legs, const Vector6d& lengths);

struct FkSolution {
  Pose pose;            ///< canonical (w >= 0)
  double residual = 0;  ///< max_n |L_n(pose) - measured_n|, m
};

/// Why a solve selected nothing. Text: toString(); the numbers behind it are in the result
/// (the residual of solutions[0] for NoSolutionNearReference, count() for Ambiguous).
enum class FkError : std::uint8_t {
  None = 0,
  NotFinite,                ///< lengths or reference pose not finite
  NotPositive,              ///< start-up solve: lengths must be finite and positive
  NoSolutionNearReference,  ///< tracking: the residual stays above the acceptance tolerance
  NoRealSolution,      ///< closed form: negative squares, lengths inconsistent with the geometry
  NoCandidateReaches,  ///< closed form: no candidate polishes down to the lengths
  NoneAboveBase,       ///< start-up rule: no candidate with the platform above the base
  NoneInStartupWorkspace,  ///< start-up rule: none above the base inside the start-up workspace
  NoneInsideWorkspace,     ///< global solve: every converged pose lies outside the workspace
  Ambiguous,               ///< global solve: several distinct poses inside the workspace fit
};
const char* toString(FkError e) noexcept;

/// The similar closed form has at most 8 real branches; a global solve of the general layout
/// keeps the 8 first (those inside its workspace first).
inline constexpr int kMaxFkSolutions = 8;

/// Fixed-capacity list of solutions: the result of a solve is built without allocating.
class FkSolutions {
 public:
  std::size_t size() const noexcept { return static_cast<std::size_t>(n_); }
  bool empty() const noexcept { return n_ == 0; }
  bool full() const noexcept { return n_ == kMaxFkSolutions; }
  /// False (nothing stored) when full.
  bool push_back(const FkSolution& s) noexcept {
    if (full()) return false;
    items_[static_cast<std::size_t>(n_++)] = s;
    return true;
  }
  void resize(std::size_t n) noexcept {
    n_ = static_cast<int>(std::min<std::size_t>(n, kMaxFkSolutions));
  }
  const FkSolution& operator[](std::size_t i) const noexcept { return items_[i]; }
  FkSolution& operator[](std::size_t i) noexcept { return items_[i]; }
  const FkSolution* begin() const noexcept { return items_.data(); }
  const FkSolution* end() const noexcept { return items_.data() + n_; }

 private:
  std::array<FkSolution, kMaxFkSolutions> items_{};
  int n_ = 0;
};

struct FkResult {
  FkSolutions solutions;  ///< candidates found (empty: none)
  int selected = -1;      ///< index into solutions; -1 if none could be chosen
  /// Upper bound on cond_2(length Jacobian) at the selected pose: ||J||_F ||J^-1||_F, within
  /// [cond_2, 6 cond_2] (conditionBound()); 0 when not computed, inf when singular.
  double condition = 0;
  double inverse_norm = 0;  ///< ||J^-1||_F at the selected pose (>= ||J^-1||_2); 0: not computed
  FkError error = FkError::None;  ///< why nothing was selected (None when selected >= 0)
  bool ok() const { return selected >= 0; }
  const Pose& pose() const { return solutions[static_cast<std::size_t>(selected)].pose; }
};

/// The paper's closed form (seed 000 sections 3.2-3.3, done by quaternion branches, design
/// point 2) for SensorLayout::Similar. Q is built and factored once here.
class SimilarForwardKinematics {
 public:
  /// Throws GeometryError: not a Similar geometry, mu <= 0 or ~1, joints on one conic
  /// (message gives cond(Q)), coincident joints.
  explicit SimilarForwardKinematics(const SensorGeometry& geometry);
  /// As above; `startup` is the workspace of the start-up rule (solve() without `near`).
  SimilarForwardKinematics(const SensorGeometry& geometry, const WorkspaceBox& startup);
  /// Condition number of Q with its columns scaled by the rms joint radius (unit-free).
  double qCondition() const { return q_condition_; }
  /// All real candidate poses (each polished by Gauss-Newton; those whose residual stays
  /// above 1e-6 x the mean length are dropped, duplicates merged), the one nearest `near`
  /// selected; without `near`, the start-up rule (docs/kinematics.md): among candidates with
  /// every platform joint above the base plane (and inside the start-up workspace if one
  /// was given) the one nearest its home (else nominalHome()).
  FkResult solve(const Vector6d& lengths, const std::optional<Pose>& near = std::nullopt,
                 bool compute_condition = true) const;
  /// The control-loop path: all 8 closed-form branches, the one nearest `near` selected and
  /// polished; the others are listed unpolished. Allocates nothing.
  FkResult track(const Vector6d& lengths, const Pose& near, bool compute_condition = false) const;
  /// The raw closed-form candidates (no polish); returns how many were written (<= 8).
  int candidates(const Vector6d& lengths, std::array<Pose, 8>& out) const;

 private:
  SensorGeometry geometry_;
  double q_condition_ = 0;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// Numeric forward kinematics for any layout (SensorLayout::General and Similar alike).
class GeneralForwardKinematics {
 public:
  GeneralForwardKinematics(const LegSet& legs, const WorkspaceBox& workspace);
  /// Gauss-Newton / Levenberg-Marquardt from `reference` (the previous estimate). Allocates
  /// nothing.
  FkResult track(const Vector6d& lengths, const Pose& reference,
                 bool compute_condition = true) const;
  /// Start-up without a prior: many starts across the workspace, accepted only if the
  /// converged poses inside it agree on one; else FkError::Ambiguous / NoneInsideWorkspace.
  FkResult solveGlobal(const Vector6d& lengths) const;
  const WorkspaceBox& workspace() const { return workspace_; }

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;  // the legs as fixed-size matrices, built once
  LegSet legs_;
  WorkspaceBox workspace_;
};

/// What services use: dispatches on the layout. With `near`, tracks from it; without, does
/// the start-up solve.
class ForwardKinematics {
 public:
  ForwardKinematics(const SensorGeometry& geometry, const WorkspaceBox& workspace);
  /// With `near`: Similar -> SimilarForwardKinematics::track, General -> track. Without:
  /// Similar -> the start-up rule in `workspace`, General -> solveGlobal.
  FkResult solve(const Vector6d& lengths, const std::optional<Pose>& near = std::nullopt,
                 bool compute_condition = true) const;
  const SensorGeometry& geometry() const { return geometry_; }

 private:
  SensorGeometry geometry_;
  std::optional<SimilarForwardKinematics> similar_;
  GeneralForwardKinematics general_;
};

}  // namespace hexapod
