#pragma once
// Checks a pose or a whole motion against the workspace before it is accepted: the user's
// workspace box (within the hard limits), sensor and actuator strokes, joint angles,
// leg-to-leg clearance (design::Feasibility) and the conditioning of the sensor layout
// (forward kinematics must stay accurate). A violation names the limit and where on the
// path it is first crossed.
#include "hexapod/design/feasibility.hpp"
#include "hexapod/kinematics/hexapod_geometry.hpp"
#include "hexapod/trajectory/design_model.hpp"
#include "hexapod/trajectory/motion.hpp"
#include "hexapod/trajectory/user_frame.hpp"

#include <optional>
#include <string>

namespace hexapod::trajectory {

/// The user's workspace: a box of the pivot translation per user axis and a largest
/// rotation angle about the pivot, both from home.
struct WorkspaceLimits {
  Eigen::Vector3d translation_half_range = Eigen::Vector3d::Constant(0.0);  ///< m, > 0
  double max_rotation = 0;                                                  ///< rad, > 0
};

struct PathViolation {
  std::string
      limit;        ///< what was crossed, e.g. "actuator 3 length at max 1.4245 m (limit 1.4200 m)"
  double time = 0;  ///< s from the start of the motion (0 for a single pose)
  double fraction = 0;   ///< of the motion's duration, 0..1
  UserPose where;        ///< user-frame pose where it is first crossed
  bool on_path = false;  ///< from checkMotion (else a single pose from checkPose)
  /// e.g. "outside the workspace at 42 % of the path (t = 1.234 s, x 12.000 mm y 0.000 mm
  /// z 0.000 mm rx 0.000 deg ...): actuator 3 length at max ..."
  std::string describe() const;
};

class PathChecker {
 public:
  /// max_sensor_condition: largest acceptable condition number of the sensor length Jacobian
  /// (the similar layout is singular at home: infinite there). Throws std::invalid_argument.
  PathChecker(const HexapodGeometry& geometry, double max_sensor_condition);

  /// First violation at one pose (`frame` gives its user coordinates), or none.
  std::optional<PathViolation> checkPose(const Pose& pose, const UserFrame& frame,
                                         const WorkspaceLimits& ws) const;
  /// First violation along the motion, sampled densely enough that no limit is crossed
  /// between samples by more than a small fraction of its margin (at most 1 mm / 1 mrad
  /// apart, at least 2 samples, both ends included), or none.
  std::optional<PathViolation> checkMotion(const Motion& m, const UserFrame& frame,
                                           const WorkspaceLimits& ws) const;

  const design::Feasibility& feasibility() const { return feasibility_; }

 private:
  design::Feasibility feasibility_;
  SensorGeometry sensors_;
  double max_condition_;
};

}  // namespace hexapod::trajectory
