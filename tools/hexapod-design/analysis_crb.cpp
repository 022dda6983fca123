// The crb analysis: the Cramer-Rao bound of the pose from the six sensors with the configured
// noise (hexapod::poseCovarianceBound), per pose, over the workspace, and as a plotted slice.
#include "analysis_support.hpp"

#include "hexapod/kinematics/environment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace hexapod::design_tool {

namespace {

Vector6d boundSd(const LegSet& legs, const Pose& pose, double sigma) {
  return poseCovarianceBound(legs, pose, sigma).diagonal().cwiseSqrt();
}

const char* kPlot = R"PY(import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/crb_xz.csv")))
xs = sorted({float(r["x_m"]) for r in rows}); zs = sorted({float(r["z_m"]) for r in rows})
grid = {(float(r["x_m"]), float(r["z_m"])): float(r["position_sd_m"]) * 1e9 for r in rows}
Z = [[grid[(x, z)] for x in xs] for z in zs]
fig, ax = plt.subplots(figsize=(7, 5.5))
m = ax.pcolormesh([1e3 * x for x in xs], [1e3 * z for z in zs], Z, shading="nearest")
fig.colorbar(m, ax=ax, label="worst-axis position sd bound (nm)")
ax.set_xlabel("x from home (mm)"); ax.set_ylabel("z from home (mm)")
ax.set_title(sys.argv[2])
fig.tight_layout(); fig.savefig(d + "/crb_xz.png", dpi=110)
)PY";

}  // namespace

std::vector<Section> analyseCrb(const Context& c) {
  const double sigma = c.geometry.sensor_noise;
  const LegSet& legs = c.model.sensors.legs;
  Section s;
  s.title = "Cramer-Rao bound of the pose from the six sensors (configured noise)";
  s.notes.push_back(fmt::format(
      "sensor noise {:.4g} nm (1 sigma, independent, Gaussian): cov(pose) >= sigma^2 (J^T J)^-1 = "
      "sigma^2 J^-1 J^-T (six sensors, six unknowns); standard deviations of the platform "
      "origin (x, y, z) and of the rotation vector (rx, ry, rz). hexapod-bench precision "
      "measures the estimator's covariance beside it (docs/precision.md).",
      sigma * 1e9));
  Table t;
  t.title = "per pose (rotations about the pivot)";
  t.columns = {Column::label("pose"),
               Column::number("sd_x", "m", 1e9, "nm", 3),
               Column::number("sd_y", "m", 1e9, "nm", 3),
               Column::number("sd_z", "m", 1e9, "nm", 3),
               Column::number("sd_rx", "rad", 1e9, "nrad", 3),
               Column::number("sd_ry", "rad", 1e9, "nrad", 3),
               Column::number("sd_rz", "rad", 1e9, "nrad", 3)};
  for (const auto& p : sensitivityPoses(c)) {
    const Pose pose = design::applyMotion(c.model.home, c.model.pivot, p.motion);
    const Vector6d sd = boundSd(legs, pose, sigma);
    t.add({p.label, sd(0), sd(1), sd(2), sd(3), sd(4), sd(5)});
  }
  s.tables.push_back(t);

  // Over the workspace: a 9 x 9 x 9 box grid at R = home, and at the largest rotation about
  // each axis (both signs) at every box point.
  const WorkspaceBox& w = c.geometry.workspace;
  const Eigen::Vector3d h = w.translation_half_range;
  Vector6d worst = Vector6d::Zero();
  int poses = 0;
  for (int ix = -4; ix <= 4; ++ix)
    for (int iy = -4; iy <= 4; ++iy)
      for (int iz = -4; iz <= 4; ++iz)
        for (int r = -1; r < 6; ++r) {
          Pose pose = c.model.home;
          pose.position += Eigen::Vector3d(ix * h.x(), iy * h.y(), iz * h.z()) / 4.0;
          if (r >= 0) {
            const double a = (r % 2 ? -1.0 : 1.0) * w.max_rotation;
            pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(r / 2))) *
                            pose.rotation;
          }
          worst = worst.cwiseMax(boundSd(legs, pose, sigma));
          ++poses;
        }
  Table tw;
  tw.title = fmt::format(
      "worst over the workspace ({} poses: 9x9x9 box, R = I and +-{:.3g} deg "
      "about each axis)",
      poses, w.max_rotation * 180 / M_PI);
  tw.columns = {Column::number("sd_x", "m", 1e9, "nm", 3),
                Column::number("sd_y", "m", 1e9, "nm", 3),
                Column::number("sd_z", "m", 1e9, "nm", 3),
                Column::number("sd_rx", "rad", 1e9, "nrad", 3),
                Column::number("sd_ry", "rad", 1e9, "nrad", 3),
                Column::number("sd_rz", "rad", 1e9, "nrad", 3)};
  tw.add({worst(0), worst(1), worst(2), worst(3), worst(4), worst(5)});
  s.tables.push_back(tw);

  // The X-Z slice at Y = 0, R = home: CSV and a plot.
  namespace fs = std::filesystem;
  fs::create_directories(c.options.out_dir);
  const std::string csv = c.options.out_dir + "/crb_xz.csv";
  {
    std::ofstream f(csv);
    f << "x_m,z_m,position_sd_m,rotation_sd_rad\n";
    for (int ix = -20; ix <= 20; ++ix)
      for (int iz = -20; iz <= 20; ++iz) {
        Pose pose = c.model.home;
        pose.position += Eigen::Vector3d(ix * h.x() / 20, 0, iz * h.z() / 20);
        const Vector6d sd = boundSd(legs, pose, sigma);
        f << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g}\n", ix * h.x() / 20, iz * h.z() / 20,
                         sd.head<3>().maxCoeff(), sd.tail<3>().maxCoeff());
      }
    if (!f) throw std::runtime_error("crb: cannot write " + csv);
  }
  const std::string py = c.options.out_dir + "/crb_xz.py";
  std::ofstream(py) << kPlot;
  const std::string title = fmt::format("{}: CRB of the position, X-Z slice (sigma {:.3g} nm)",
                                        c.geometry.name, sigma * 1e9);
  const std::string cmd =
      "/usr/bin/python3 '" + py + "' '" + c.options.out_dir + "' '" + title + "' > /dev/null 2>&1";
  const bool plotted = fs::exists("/usr/bin/python3") && std::system(cmd.c_str()) == 0;
  s.notes.push_back("files: " + csv + (plotted ? ", " + c.options.out_dir + "/crb_xz.png" : "") +
                    (plotted ? "" : " (no plot: /usr/bin/python3 with matplotlib not found)"));
  return {s};
}

}  // namespace hexapod::design_tool
