#pragma once
// Geometry validation with the reason and the number (issue 2 section 2, design points 1
// and 4 in docs/kinematics.md): checks at configuration time, and the conditioning of a leg set
// over a workspace expressed as the pose uncertainty a given sensor noise gives.
#include "hexapod/kinematics/forward.hpp"

#include <vector>

namespace hexapod {

/// 2-norm condition number of the paper's Q (seed 000 eq. 14) for planar base joints (x, y;
/// z ignored), with its columns scaled by powers of the rms joint radius so the number does
/// not depend on the unit of length. ~1e16 or inf when the joints lie on one conic.
double similarQCondition(double mu, const Points6& base);

/// Throws GeometryError for a Similar geometry that cannot be solved in closed form:
/// mu not finite or <= 0; |mu - 1| < 1e-3 (parallel sensors); base joints not in z = 0 or
/// platform joints not mu x base; coincident joints; cond(Q) > max_q_condition (the six base
/// joints on one conic: circle, ellipse, line pair...). Each message gives the number.
void validateSimilarGeometry(const SensorGeometry& geometry, double max_q_condition = 1e10);
/// checkLegSet for every layout plus validateSimilarGeometry for Similar.
void validateSensorGeometry(const SensorGeometry& geometry);

/// Sensitivity of a leg set at one pose: dpose = J^-1 dl, sensor noise sigma on every leg,
/// independent. Noise figures are 1-sigma along the worst direction (sqrt of the largest
/// eigenvalue of the position / rotation block of sigma^2 (J^T J)^-1), for the platform
/// origin and the retract() rotation. inf (never NaN) where J is singular.
struct PoseNoise {
  double condition = 0;
  double position_noise_m = 0;
  double rotation_noise_rad = 0;
};
PoseNoise poseNoise(const LegSet& legs, const Pose& pose, double sensor_noise_m);

/// Worst case over a grid of poses.
struct Conditioning {
  double worst_condition = 0;     ///< max cond(J) over the grid (inf if singular somewhere)
  double position_noise_m = 0;    ///< max position noise over the grid (m)
  double rotation_noise_rad = 0;  ///< max rotation noise over the grid (rad)
  Pose worst_pose;                ///< where worst_condition occurs
  int poses = 0;                  ///< grid size
};

/// The evaluation grid of a workspace: home; pure tilts (horizontal rotation axes: X, Y and
/// the diagonals) of 1 mrad, half and full max_rotation; pure rotations about Z; tilt+yaw
/// combinations (3 mrad + 3 mrad, and max/2 + max/2); translations to the faces and corners
/// of the box, alone and with a tilt+yaw. Rotations are about the home platform origin.
std::vector<Pose> conditioningGrid(const WorkspaceBox& workspace);
Conditioning evaluateConditioning(const LegSet& legs, const std::vector<Pose>& poses,
                                  double sensor_noise_m);
Conditioning evaluateConditioning(const LegSet& legs, const WorkspaceBox& workspace,
                                  double sensor_noise_m);

}  // namespace hexapod
