#pragma once
// Internal to hexapod_kinematics: the fused residual/Jacobian and the Gauss-Newton /
// Levenberg-Marquardt polish shared by the similar and general forward kinematics.
// Fixed-size Eigen only: nothing here allocates.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

namespace hexapod::detail {

/// Joint coordinates as 3x6 matrices (columns = legs) for cache-friendly loops.
struct LegMatrices {
  Eigen::Matrix<double, 3, 6> base;
  Eigen::Matrix<double, 3, 6> platform;
  double scale = 1;  ///< characteristic length (rms platform joint radius, >= 1e-3 m)
  explicit LegMatrices(const LegSet& legs);
};

/// r = lengths(pose) - measured; when J != nullptr also the length Jacobian (retract()
/// parameterisation, same as lengthJacobian()).
void residualJacobian(const LegMatrices& legs, const Pose& pose, const Vector6d& measured,
                      Vector6d& r, Matrix6d* J);

struct PolishStats {
  double residual = 0;  ///< max |r| at the returned pose (m)
  int iterations = 0;
  bool converged = false;  ///< step fell to rounding level
};

/// Gauss-Newton on the six length equations, Levenberg-Marquardt steps where GN does not
/// reduce the residual (singular or far). Returns the best pose seen; never non-finite.
/// `J_out`: the length Jacobian at the returned pose (for the conditioning, without a second
/// evaluation).
PolishStats polish(const LegMatrices& legs, const Vector6d& measured, Pose& pose,
                   int max_iterations = 30, Matrix6d* J_out = nullptr);

/// LU with partial pivoting of a 6x6 matrix, fully fixed-size: the same algorithm as
/// Eigen::PartialPivLU, whose unblocked kernel runs on dynamic-size blocks and costs about
/// twice as much at this size (perf on hexapod-bench fk). `ok` is false when a pivot is zero
/// or not finite; solve() then gives non-finite values, as Eigen's does.
class Lu6 {
 public:
  explicit Lu6(const Matrix6d& m) noexcept;
  bool ok() const noexcept { return ok_; }
  Vector6d solve(const Vector6d& b) const noexcept;
  /// ||m^-1||_F (inf when !ok()).
  double inverseFrobeniusNorm() const noexcept;

 private:
  double a_[6][6];  // L (unit diagonal, below) and U (on and above), rows permuted
  int perm_[6];
  bool ok_ = true;
};

/// |dP| + scale * angle: the distance used to pick the candidate nearest a reference.
double poseDistance(const Pose& a, const Pose& b, double scale);

/// Small, allocation-free rotation angle between two unit quaternions (rad).
double quaternionAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace hexapod::detail
