// The workspace analysis: envelope slices, their text summary and their files.
#include "analysis_support.hpp"

#include "hexapod/design/workspace.hpp"
#include "plot_style.hpp"
#include "workspace_output.hpp"

#include <fmt/format.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

namespace hexapod::design_tool {

// ------------------------------------------------------------------------------ workspace
std::vector<Section> analyseWorkspace(const Context& c) {
  const design::Feasibility feasibility(c.model);
  std::vector<Section> out;
  for (const std::string& plane : c.options.slices) {
    design::SliceOptions o;
    o.plane = plane == "xy" ? design::SlicePlane::XY : design::SlicePlane::XZ;
    o.offset = o.plane == design::SlicePlane::XY ? c.options.z : 0.0;
    o.rays = c.options.rays;
    // Progress on stderr once a slice has taken more than a second, twice a second after
    // that ('\r' on a terminal, one line per update otherwise).
    const auto start = std::chrono::steady_clock::now();
    const bool tty = isatty(STDERR_FILENO) != 0;
    double last = -1;
    o.progress = [&](int done, int total) {
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const bool final = done == total;
      if ((t > 1.0 && t - last >= 0.5) || (final && last >= 0)) {
        std::fprintf(stderr, "%sworkspace %s: %d/%d rays (%.1f s)%s", tty ? "\r" : "",
                     plane.c_str(), done, total, t, tty && !final ? "" : "\n");
        last = t;
      }
    };
    const design::Slice slice = design::workspaceSlice(feasibility, o);
    Section s;
    s.title = o.plane == design::SlicePlane::XZ
                  ? "Workspace slice X-Z at Y = 0 (paper Figure 4)"
                  : "Workspace slice X-Y at Z = home " + fmt::format("{:+.4g}", o.offset * 1e3) +
                        " mm (paper Figure 5)";
    s.notes.emplace_back(
        "translations of the platform from home without rotation; limits (joint angles from the "
        "mounting axes, clearance between any two legs: actuators, sensors, actuator-sensor):");
    for (const auto& line : captionLines(c.model)) s.notes.push_back("  " + line);
    s.notes.push_back(std::to_string(o.rays) + " rays, boundary by march (" +
                      std::to_string(o.march_steps) + " steps to " +
                      fmt::format("{:.3g}", o.max_radius) + " m) and bisection to " +
                      fmt::format("{:.2g}", o.tolerance * 1e6) + " um");
    for (const auto& w : feasibility.warnings()) s.notes.push_back("note: " + w);
    if (!slice.centre_feasible) {
      s.notes.push_back("the slice centre is outside the workspace: " +
                        slice.centre_limit.describe());
    } else {
      double rmin = 1e9, rmax = 0, amin = 0, amax = 0;
      std::map<Constraint, int> rays;  // in legend order, as in the plots
      for (const auto& p : slice.points) {
        if (p.radius < rmin) {
          rmin = p.radius;
          amin = p.angle;
        }
        if (p.radius > rmax) {
          rmax = p.radius;
          amax = p.angle;
        }
        ++rays[p.limited ? constraintOf(p.limit) : Constraint::None];
      }
      s.notes.push_back("boundary radius: min " + fmt::format("{:.2f}", rmin * 1e3) + " mm at " +
                        fmt::format("{:.1f}", amin / kDeg) + " deg, max " +
                        fmt::format("{:.2f}", rmax * 1e3) + " mm at " +
                        fmt::format("{:.1f}", amax / kDeg) + " deg");
      for (const auto& [k, n] : rays) s.notes.push_back("limited by " + legendEntry(k, c.model, n));
    }
    const WrittenFiles files =
        writeSliceFiles(slice, plane, c.options.out_dir, c.geometry.name, c.model);
    if (c.options.out_dir_is_default) {
      std::error_code ec;
      const auto where = std::filesystem::absolute(c.options.out_dir, ec);
      s.notes.push_back("files in " + (ec ? c.options.out_dir : where.string()) +
                        " (the default folder; --out-dir DIR to choose)");
    }
    for (const auto& f : files.files) s.notes.push_back("wrote " + f);
    if (!files.note.empty()) s.notes.push_back(files.note);
    const char* second = o.plane == design::SlicePlane::XZ ? "z" : "y";
    Table t;
    t.title = c.options.full_tables
                  ? "boundary"
                  : "boundary (every 15 deg; --csv/--json or the CSV file for every ray)";
    t.columns = {Column::number("angle", "rad", 1 / kDeg, "deg", 1),
                 Column::number("radius", "m", 1e3, "mm", 2),
                 Column::number("x", "m", 1e3, "mm", 2), Column::number(second, "m", 1e3, "mm", 2),
                 Column::label("limited_by")};
    const int every =
        c.options.full_tables ? 1 : std::max(1, static_cast<int>(std::lround(o.rays / 24.0)));
    for (std::size_t i = 0; i < slice.points.size(); i += every) {
      const auto& p = slice.points[i];
      t.add({p.angle, p.radius, p.u, p.v,
             p.limited ? p.limit.describe() : std::string("(none within max radius)")});
    }
    s.tables.push_back(t);
    out.push_back(s);
  }
  return out;
}

}  // namespace hexapod::design_tool
