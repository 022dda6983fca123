#pragma once
// What the design analyses need to know about a hexapod, and user motions about the pivot.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace hexapod::design {

/// One leg set with its limits (SI).
struct LegSetModel {
  std::string name = "leg";  ///< for messages: "actuator", "sensor"
  LegSet legs;
  Points6 base_axes;      ///< joint mounting axes, unit, base frame (sense base -> platform)
  Points6 platform_axes;  ///< unit, platform frame
  double min_length = 0;  ///< m
  double max_length = std::numeric_limits<double>::infinity();  ///< m
  double max_base_joint_angle = M_PI;                           ///< rad from base_axes
  double max_platform_joint_angle = M_PI;                       ///< rad from platform_axes
  double leg_diameter = 0;                                      ///< m
};

/// Both leg sets, the home pose and the pivot (platform frame).
struct DesignModel {
  LegSetModel actuators;
  LegSetModel sensors;
  Pose home;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
};

/// Sets the mounting axes of `set` to its leg directions at `home` (joint angles 0 there).
void setAxesFromHome(LegSetModel& set, const Pose& home);

/// A user motion m = (dx, dy, dz [m, base axes], rx, ry, rz [rad, fixed base axes X then Y
/// then Z, about the pivot]) applied to `from`: rotate about the pivot (a platform-frame
/// point), then translate. The pivot ends up displaced by (dx, dy, dz).
Pose applyMotion(const Pose& from, const Eigen::Vector3d& pivot_platform, const Vector6d& m);

/// d lengths / d m at `pose` for the motion coordinates of applyMotion (rotations about the
/// pivot): lengthJacobian(legs, pose) * [[I, -[P - c]x], [0, I]], c the pivot in base frame.
Matrix6d motionJacobian(const LegSet& legs, const Pose& pose,
                        const Eigen::Vector3d& pivot_platform);

/// Names of the six motion axes, for tables: "x", "y", "z", "rx", "ry", "rz".
const char* axisName(int axis);

}  // namespace hexapod::design
