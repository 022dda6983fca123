#pragma once
// The hexapod geometry file (schema: common/config/proto/geometry.proto) as C++ structs.
#include "hexapod/config/text_proto.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <string>

namespace hexapod {

namespace config {
class HexapodGeometry;  // generated from geometry.proto
}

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

/// A loaded, validated geometry file.
struct HexapodGeometry {
  std::string name;
  std::string description;
  std::string source;             ///< the file it came from
  LegSet actuators;
  SensorGeometry sensors;
  Pose home;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< m, platform frame
  Payload payload;
  Limits limits;
  WorkspaceBox workspace;         ///< its home is `home`
  JointAxes actuator_axes;
  JointAxes sensor_axes;
  double actuator_axial_stiffness = 0;  ///< N/m per leg
  double sensor_axial_stiffness = 0;    ///< N/m per leg (0: not given)
  double sensor_noise = 0;              ///< m, 1 sigma per sensor reading
};

/// Loads and validates a geometry file. Throws ConfigError "<file>:<line>:<col>: <field>:
/// <what>" for syntax errors, unknown fields, missing content (fewer than 6 joints, no
/// payload...), out-of-range values (non-finite, mass <= 0, min >= max stroke, home lengths
/// outside the strokes...) and geometry the kinematics rejects (checkLegSet).
HexapodGeometry loadGeometry(const std::string& path);

/// The same checks on an already parsed message; `where` maps fields to lines.
HexapodGeometry geometryFromMessage(const config::HexapodGeometry& msg,
                                    const TextProtoLocations& where);

}  // namespace hexapod
