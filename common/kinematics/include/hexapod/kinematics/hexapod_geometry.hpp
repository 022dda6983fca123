#pragma once
// A whole hexapod as the math sees it: both leg sets, home, pivot, payload, limits,
// workspace, stiffness, sensor noise. Plain structs (Eigen only) so that every math library
// can take one; common/config fills it from the geometry file (geometry.proto) and validates
// it there, with file:line:field errors.
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <string>

namespace hexapod {

/// Limits of one leg set (SI).
struct LegLimits {
  double min_length = 0;                ///< m, joint centre to joint centre
  double max_length = 0;                ///< m
  double max_base_joint_angle = 0;      ///< rad, from the base joint's mounting axis
  double max_platform_joint_angle = 0;  ///< rad, from the platform joint's mounting axis
  double leg_diameter = 0;              ///< m, for leg-to-leg clearance
};

struct Limits {
  LegLimits actuators;
  LegLimits sensors;
};

/// Mounting axes of the joints of one leg set (unit vectors, sense base -> platform joint):
/// base axes in the base frame, platform axes in the platform frame.
struct JointAxes {
  Points6 base;
  Points6 platform;
};

/// A hexapod geometry (as loaded and validated by hexapod::loadGeometry in common/config).
struct HexapodGeometry {
  std::string name;
  std::string description;
  std::string source;  ///< the file it came from
  LegSet actuators;
  SensorGeometry sensors;
  Pose home;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< m, platform frame
  Payload payload;
  Limits limits;
  WorkspaceBox workspace;  ///< its home is `home`
  JointAxes actuator_axes;
  JointAxes sensor_axes;
  double actuator_axial_stiffness = 0;  ///< N/m per leg
  double sensor_axial_stiffness = 0;    ///< N/m per leg (0: not given)
  double sensor_noise = 0;              ///< m, 1 sigma per sensor reading
  ThermalModel thermal;                 ///< expansion coefficients (all 0 when not given)
  WindSpectrum wind;                    ///< wind on the payload (off when not given)
};

}  // namespace hexapod
