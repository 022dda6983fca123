#pragma once
// A straight point-to-point move in pose space: the pivot point moves on a straight line,
// the rotation is a slerp about the pivot, and both follow one jerk-limited scalar profile
// s(t) in [0, 1], so every axis starts, accelerates and stops together.
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/trajectory/scurve.hpp"

namespace hexapod::trajectory {

struct MoveLimits {
  Limits translation{0.005, 0.01, 0.05};  ///< of the pivot: m/s, m/s^2, m/s^3
  Limits rotation{0.005, 0.01, 0.05};     ///< rad/s, rad/s^2, rad/s^3
};

/// One sample of the move. Velocity / acceleration are [linear of the platform origin;
/// angular] in the base frame (the retract() parameterisation); s in [0, 1].
struct PoseSample {
  Pose pose;
  Vector6d velocity = Vector6d::Zero();
  Vector6d acceleration = Vector6d::Zero();
  double s = 0;
  bool done = false;  ///< t >= duration: pose is exactly the goal
};

class PointToPointMove {
 public:
  /// pivot_platform: the point (platform frame) that moves on the straight line and about
  /// which the platform rotates. Throws std::invalid_argument for invalid limits / poses.
  PointToPointMove(const Pose& start, const Pose& goal, const Eigen::Vector3d& pivot_platform,
                   const MoveLimits& limits);

  double duration() const { return profile_.duration(); }
  const Pose& start() const { return start_; }
  const Pose& goal() const { return goal_; }
  /// t in seconds from the start of the move; clamped to [0, duration()]. Exactly the start
  /// pose at t <= 0 and exactly the goal pose at t >= duration(). Allocates nothing.
  PoseSample sample(double t) const;

 private:
  Pose start_, goal_;
  Eigen::Vector3d pivot_;
  Eigen::Vector3d pivot_start_, pivot_delta_;  // base frame
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitX();
  double angle_ = 0;
  ScurveProfile profile_;  // over s in [0, 1]
};

}  // namespace hexapod::trajectory
