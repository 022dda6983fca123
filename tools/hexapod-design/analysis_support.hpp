#pragma once
// Helpers shared by the analyses: motion text, leg labels, poses from options, limit notes and
// the poses the sensitivity analyses (reverse-resolution, conditioning) evaluate.
#include "analyses.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::design_tool {

constexpr double kDeg = M_PI / 180.0;

/// "x 1 mm, y 0 mm, ... rz 0.1 deg" for a motion from home (SI in).
std::string motionText(const Vector6d& m);
/// "leg 1" for n = 0.
std::string legLabel(int n);
/// 0: actuators, 1: sensors.
const design::LegSetModel& legSet(const Context& c, int s);
/// The pose a motion from home gives (home when there is none).
Pose poseAt(const Context& c, const std::optional<Vector6d>& m);
/// Adds a WARNING note when `pose` is outside the motion limits (the analysis still runs).
void noteLimits(const Context& c, const Pose& pose, Section& s);

struct LabelledPose {
  std::string label;
  Vector6d motion;
};

/// Home, pure tilts and yaw (where the paper's similar layout is singular), a small tilt+yaw
/// (where it is merely bad), translations and the workspace extremes; --at first if given.
std::vector<LabelledPose> sensitivityPoses(const Context& c);

}  // namespace hexapod::design_tool
