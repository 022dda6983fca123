#pragma once
// The topics' pose (msg::PlatformPose: position in m, quaternion w, x, y, z; idl/Pose.idl) as
// the kinematics Pose (p_base = R p_platform + P).
#include "hexapod/kinematics/pose.hpp"

#include <hexapod/idl/Pose.h>

namespace hexapod::dds {

inline Pose toPose(const msg::PlatformPose& p) {
  Pose o;
  o.position = Eigen::Vector3d(p.position_m()[0], p.position_m()[1], p.position_m()[2]);
  o.rotation = Eigen::Quaterniond(p.quaternion()[0], p.quaternion()[1], p.quaternion()[2],
                                  p.quaternion()[3]);
  return o;
}

}  // namespace hexapod::dds
