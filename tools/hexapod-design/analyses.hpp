#pragma once
// The analyses of hexapod-design; each returns report sections (SI values, display units).
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/design/model.hpp"
#include "hexapod/trajectory/design_model.hpp"
#include "report.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::design_tool {

struct Options {
  Vector6d steps;                     ///< resolution: dx, dy, dz (m), rx, ry, rz (rad)
  double sensor_resolution = 5e-9;    ///< m
  double actuator_resolution = 5e-9;  ///< m
  std::optional<Vector6d> from, to;   ///< joint-angles: user motions from home
  std::optional<Vector6d> at;         ///< loads, stiffness, reverse-resolution: pose
  std::optional<double> elevation;    ///< loads: rad
  std::vector<std::string> slices;    ///< workspace: "xz", "xy"
  double z = 0;                       ///< workspace xy: z offset from home (m)
  int rays = 360;
  std::string out_dir = "hexapod-design-out";  ///< workspace: where CSV and plots go
  bool out_dir_is_default = true;              ///< say where they went
  bool full_tables = false;                    ///< machine output: every workspace ray
  Options();
};

struct Context {
  HexapodGeometry geometry;
  design::DesignModel model;
  Options options;
};

/// The planner's path check uses the same model: one definition, in common/trajectory.
inline design::DesignModel toDesignModel(const HexapodGeometry& g) {
  return trajectory::designModelOf(g);
}

std::vector<Section> analyseLegs(const Context& c);
std::vector<Section> analyseResolution(const Context& c);
std::vector<Section> analyseReverseResolution(const Context& c);
std::vector<Section> analyseJointAngles(const Context& c);
std::vector<Section> analyseLoads(const Context& c);
std::vector<Section> analyseStiffness(const Context& c);
std::vector<Section> analyseWorkspace(const Context& c);
std::vector<Section> analyseConditioning(const Context& c);
/// The Cramer-Rao bound of the pose (writes <out_dir>/crb_xz.csv and crb_xz.png).
std::vector<Section> analyseCrb(const Context& c);

/// Workspace slice files: <dir>/workspace_<plane>.csv and a PNG + SVG plot (gnuplot, else
/// /usr/bin/python3 with matplotlib). Returns the files written and a note on the plotter.
struct WrittenFiles {
  std::vector<std::string> files;
  std::string note;
};

}  // namespace hexapod::design_tool
