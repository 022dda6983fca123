#include "analysis_support.hpp"

#include "hexapod/design/feasibility.hpp"

#include <fmt/format.h>

namespace hexapod::design_tool {

std::string motionText(const Vector6d& m) {
  return fmt::format(
      "x {:.4g} mm, y {:.4g} mm, z {:.4g} mm, rx {:.4g} deg, ry {:.4g} deg, rz {:.4g} deg",
      m(0) * 1e3, m(1) * 1e3, m(2) * 1e3, m(3) / kDeg, m(4) / kDeg, m(5) / kDeg);
}

std::string legLabel(int n) { return "leg " + std::to_string(n + 1); }

const design::LegSetModel& legSet(const Context& c, int s) {
  return s == 0 ? c.model.actuators : c.model.sensors;
}

Pose poseAt(const Context& c, const std::optional<Vector6d>& m) {
  return m ? design::applyMotion(c.model.home, c.model.pivot, *m) : c.model.home;
}

// A note when `pose` is outside the motion limits (the analysis still runs).
void noteLimits(const Context& c, const Pose& pose, Section& s) {
  const design::Feasibility f(c.model);
  if (const auto v = f.check(pose)) {
    s.notes.push_back(std::string("WARNING: this pose is outside the motion limits: ") +
                      design::limitKindName(v->kind) + std::string(", ") + v->set + " " +
                      std::to_string(v->leg) + " (value " + fmt::format("{:.6g}", v->value) +
                      ", limit " + fmt::format("{:.6g}", v->bound) + ")");
  }
}

// Poses for the sensitivity analyses: home, pure tilts and yaw (where the paper's similar
// layout is singular), a small tilt+yaw (where it is merely bad), translations, and the
// workspace extremes. Rotations about the pivot.
std::vector<LabelledPose> sensitivityPoses(const Context& c) {
  const WorkspaceBox& w = c.geometry.workspace;
  auto m = [](double x, double y, double z, double rx, double ry, double rz) {
    Vector6d v;
    v << x, y, z, rx, ry, rz;
    return v;
  };
  std::vector<LabelledPose> p = {
      {"home", m(0, 0, 0, 0, 0, 0)},
      {"tilt rx 1 mrad", m(0, 0, 0, 1e-3, 0, 0)},
      {"tilt ry 1 mrad", m(0, 0, 0, 0, 1e-3, 0)},
      {"yaw rz 1 mrad", m(0, 0, 0, 0, 0, 1e-3)},
      {"tilt+yaw rx 3, rz 3 mrad", m(0, 0, 0, 3e-3, 0, 3e-3)},
      {"tilt+yaw rx 30, ry 20, rz 30 mrad", m(0, 0, 0, 30e-3, 20e-3, 30e-3)},
      {"x +50 mm", m(0.05, 0, 0, 0, 0, 0)},
      {"x 50, y -30, z 20 mm; rx 3, ry -2, rz 5 mrad", m(0.05, -0.03, 0.02, 3e-3, -2e-3, 5e-3)},
      {"max tilt rx", m(0, 0, 0, w.max_rotation, 0, 0)},
      {"corner +x +y +z", m(w.translation_half_range.x(), w.translation_half_range.y(),
                            w.translation_half_range.z(), 0, 0, 0)},
      {"corner + max tilt/yaw",
       m(w.translation_half_range.x(), -w.translation_half_range.y(), w.translation_half_range.z(),
         w.max_rotation / 2, 0, w.max_rotation / 2)},
  };
  if (c.options.at) p.insert(p.begin(), {"--at", *c.options.at});
  return p;
}

Options::Options() { steps << 1e-4, 1e-4, 1e-4, 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg; }

}  // namespace hexapod::design_tool
