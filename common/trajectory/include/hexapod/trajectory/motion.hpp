#pragma once
// What the planner executes: a motion gives the setpoint as a function of the time since it
// started. Straight-line moves (PointToPointMove), controlled stops and blends are motions;
// every one is jerk-limited within its MoveLimits and ends at rest.
#include "hexapod/trajectory/move.hpp"

#include <memory>

namespace hexapod::trajectory {

class Motion {
 public:
  virtual ~Motion() = default;
  /// t: s since the motion started, clamped to [0, duration()]; exactly goal() at the end.
  virtual PoseSample sample(double t) const = 0;
  virtual double duration() const = 0;
  virtual Pose goal() const = 0;
};

/// A straight-line move (translation of the pivot on a line, rotation about it by slerp, one
/// jerk-limited profile). Throws std::invalid_argument as PointToPointMove does.
std::unique_ptr<Motion> makeMove(const Pose& start, const Pose& goal,
                                 const Eigen::Vector3d& pivot_platform, const MoveLimits& limits);

/// A controlled stop from `now` (a sample of the running motion or of tracking, with its
/// velocity and acceleration): jerk-limited deceleration to rest along the current direction
/// of motion in pivot coordinates (pivot velocity and angular velocity scaled by one profile),
/// so a stop during a straight-line move stays on that line. Continuous in velocity and
/// acceleration; within `limits` (if `now` is already over them, it decelerates at once).
std::unique_ptr<Motion> makeStop(const PoseSample& now, const Eigen::Vector3d& pivot_platform,
                                 const MoveLimits& limits);

/// A new goal while `current` is running (at its time t_now): the remaining motion is
/// replaced by a smooth one to `goal` — setpoint, velocity and acceleration continuous at the
/// switch, velocity / acceleration / jerk within `limits` throughout, ending at rest at goal.
/// The result's t = 0 is the switch instant.
std::unique_ptr<Motion> makeBlend(const std::shared_ptr<const Motion>& current, double t_now,
                                  const Pose& goal, const Eigen::Vector3d& pivot_platform,
                                  const MoveLimits& limits);

}  // namespace hexapod::trajectory
