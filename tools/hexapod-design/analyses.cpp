#include "analyses.hpp"

#include "hexapod/design/joint_angles.hpp"
#include "hexapod/design/loads.hpp"
#include "hexapod/design/resolution.hpp"
#include "hexapod/design/workspace.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "workspace_output.hpp"

#if __has_include("hexapod/kinematics/validate.hpp")
#include "hexapod/kinematics/validate.hpp"
#define HEXAPOD_DESIGN_HAVE_VALIDATE 1
#endif

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

namespace hexapod::design_tool {
namespace {

constexpr double kDeg = M_PI / 180.0;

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

struct LabelledPose {
  std::string label;
  Vector6d motion;
};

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

}  // namespace

Options::Options() { steps << 1e-4, 1e-4, 1e-4, 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg; }

// ---------------------------------------------------------------------------------- legs
std::vector<Section> analyseLegs(const Context& c) {
  Section s;
  s.title = "Nominal leg lengths at home";
  s.notes.push_back("home: position (" + fmt::format("{:.4f}", c.model.home.position.x()) + ", " +
                    fmt::format("{:.4f}", c.model.home.position.y()) + ", " +
                    fmt::format("{:.4f}", c.model.home.position.z()) +
                    ") m; pivot (platform frame) (" + fmt::format("{:.4f}", c.model.pivot.x()) +
                    ", " + fmt::format("{:.4f}", c.model.pivot.y()) + ", " +
                    fmt::format("{:.4f}", c.model.pivot.z()) + ") m");
  s.notes.push_back(
      std::string("sensor layout: ") +
      (c.geometry.sensors.layout == SensorLayout::Similar
           ? "similar (the paper's; mu = " + fmt::format("{:.4g}", c.geometry.sensors.mu) + ")"
           : "general"));
  for (int k = 0; k < 2; ++k) {
    const design::LegSetModel& set = legSet(c, k);
    const Vector6d len = legLengths(set.legs, c.model.home);
    const double cond = conditionNumber(lengthJacobian(set.legs, c.model.home));
    s.notes.push_back(set.name + "s: cond(J) at home = " + fmt::format("{:.4g}", cond) +
                      (std::isfinite(cond) && cond < 1e10 ? "" : "  (SINGULAR at home)"));
    Table t;
    t.title = set.name + "s";
    t.columns = {Column::label("leg"),
                 Column::number("length", "m", 1e3, "mm", 3),
                 Column::number("min", "m", 1e3, "mm", 3),
                 Column::number("max", "m", 1e3, "mm", 3),
                 Column::number("to_min", "m", 1e3, "mm", 3),
                 Column::number("to_max", "m", 1e3, "mm", 3),
                 Column::number("base_joint_angle", "rad", 1 / kDeg, "deg", 3),
                 Column::number("platform_joint_angle", "rad", 1 / kDeg, "deg", 3)};
    const design::JointAngles a = design::jointAngles(set, c.model.home, c.model.home);
    for (int n = 0; n < 6; ++n) {
      t.add({legLabel(n), len(n), set.min_length, set.max_length, len(n) - set.min_length,
             set.max_length - len(n), a.base_from_axis(n), a.platform_from_axis(n)});
    }
    s.tables.push_back(t);
  }
  return {s};
}

// ---------------------------------------------------------------------------- resolution
std::vector<Section> analyseResolution(const Context& c) {
  Section s;
  s.title = "Resolution table (design paper Table 1): leg-length changes for single steps";
  s.notes.push_back(
      "steps: " + motionText(c.options.steps) +
      " (rotations about fixed base axes through the pivot); exact inverse kinematics");
  s.notes.push_back(
      "second-order effects show where the first-order change is ~0 (the paper's 0.0001 entries)");
  for (int k = 0; k < 2; ++k) {
    const design::LegSetModel& set = legSet(c, k);
    const Matrix6d T =
        design::resolutionTable(set.legs, c.model.home, c.model.pivot, c.options.steps);
    Table t;
    t.title = set.name + " length changes";
    t.columns = {Column::label("leg")};
    for (int i = 0; i < 6; ++i) {
      Column col = Column::number(std::string("dl_for_") + design::axisName(i), "m", 1e6, "um", 4);
      t.columns.push_back(col);
    }
    for (int n = 0; n < 6; ++n) {
      std::vector<Cell> row = {legLabel(n)};
      for (int i = 0; i < 6; ++i) row.push_back(T(n, i));
      t.add(row);
    }
    s.tables.push_back(t);
  }
  return {s};
}

// -------------------------------------------------------------------- reverse-resolution
std::vector<Section> analyseReverseResolution(const Context& c) {
  std::vector<Section> out;
  const auto poses = sensitivityPoses(c);
  for (int k = 1; k >= 0; --k) {  // sensors first: that is where the layouts differ
    const design::LegSetModel& set = legSet(c, k);
    const double r = k == 0 ? c.options.actuator_resolution : c.options.sensor_resolution;
    Section s;
    s.title = "Platform resolution from one " + set.name + " resolution step of " +
              fmt::format("{:.4g}", r * 1e9) + " nm";
    s.notes.push_back(
        "worst case: every leg off by up to one step with the worst signs, r * sum_n |J^-1(k,n)|;");
    s.notes.push_back(
        "1-sigma: independent leg errors of 1-sigma r, r * |row k of J^-1|. J = d lengths / d "
        "motion");
    s.notes.push_back(
        "(translations of the pivot, rotations about it). inf: the legs are singular there (cond > "
        "1e10).");
    Table worst, sigma;
    worst.title = set.name + "s: worst case";
    sigma.title = set.name + "s: 1-sigma";
    for (Table* t : {&worst, &sigma}) {
      t->columns = {Column::label("pose"), Column::number("condition", "", 1, "", 1)};
      for (int i = 0; i < 6; ++i) {
        t->columns.push_back(i < 3 ? Column::number(design::axisName(i), "m", 1e9, "nm", 2)
                                   : Column::number(design::axisName(i), "rad", 1e9, "nrad", 2));
      }
    }
    int singular = 0;
    for (const auto& p : poses) {
      const auto res = design::platformResolution(
          set.legs, design::applyMotion(c.model.home, c.model.pivot, p.motion), c.model.pivot, r);
      singular += res.singular;
      std::vector<Cell> rw = {p.label, res.condition}, rs = {p.label, res.condition};
      for (int i = 0; i < 6; ++i) {
        rw.push_back(res.worst_case(i));
        rs.push_back(res.one_sigma(i));
      }
      worst.add(rw);
      sigma.add(rs);
    }
    if (singular > 0) {
      s.notes.push_back("WARNING: the " + set.name + "s are singular at " +
                        std::to_string(singular) + " of " + std::to_string(poses.size()) +
                        " poses: they cannot resolve the platform pose there.");
    }
    s.tables = {worst, sigma};
    out.push_back(s);
  }
  return out;
}

// --------------------------------------------------------------------------- joint-angles
std::vector<Section> analyseJointAngles(const Context& c) {
  // Default move: half the workspace in x, a quarter in y and z and a quarter of the
  // largest rotation about each axis.
  const WorkspaceBox& w = c.geometry.workspace;
  Vector6d to;
  to << w.translation_half_range.x() / 2, w.translation_half_range.y() / 4,
      w.translation_half_range.z() / 4, w.max_rotation / 4, w.max_rotation / 4, w.max_rotation / 4;
  if (c.options.to) to = *c.options.to;
  const Vector6d from = c.options.from.value_or(Vector6d::Zero());
  const Pose p0 = design::applyMotion(c.model.home, c.model.pivot, from);
  const Pose pf = design::applyMotion(c.model.home, c.model.pivot, to);
  Section s;
  s.title = "Joint angles over a move";
  s.notes.push_back("from: " + motionText(from) + " (relative to home)");
  s.notes.push_back("to:   " + motionText(to));
  s.notes.push_back(
      "swing = acos((Lf^2 + L0^2 - D^2) / (2 Lf L0)) (paper eq. 2 with the division it lacks);");
  s.notes.push_back(
      "from axis = angle between the leg at 'to' and the joint's mounting axis (what the limit "
      "applies to)");
  noteLimits(c, pf, s);
  for (int k = 0; k < 2; ++k) {
    const design::LegSetModel& set = legSet(c, k);
    const design::JointAngles a = design::jointAngles(set, p0, pf);
    const Vector6d l0 = legLengths(set.legs, p0);
    const Vector6d lf = legLengths(set.legs, pf);
    Table t;
    t.title = set.name + "s (limits: base " +
              fmt::format("{:.2f}", set.max_base_joint_angle / kDeg) + " deg, platform " +
              fmt::format("{:.2f}", set.max_platform_joint_angle / kDeg) + " deg)";
    t.columns = {Column::label("leg"),
                 Column::number("length_from", "m", 1e3, "mm", 3),
                 Column::number("length_to", "m", 1e3, "mm", 3),
                 Column::number("base_swing", "rad", 1 / kDeg, "deg", 3),
                 Column::number("platform_swing", "rad", 1 / kDeg, "deg", 3),
                 Column::number("base_from_axis", "rad", 1 / kDeg, "deg", 3),
                 Column::number("platform_from_axis", "rad", 1 / kDeg, "deg", 3),
                 Column::label("status")};
    for (int n = 0; n < 6; ++n) {
      std::string status = "ok";
      if (lf(n) < set.min_length || lf(n) > set.max_length) status = "STROKE";
      if (a.base_from_axis(n) > set.max_base_joint_angle) status = "BASE JOINT LIMIT";
      if (a.platform_from_axis(n) > set.max_platform_joint_angle) status = "PLATFORM JOINT LIMIT";
      t.add({legLabel(n), l0(n), lf(n), a.base_swing(n), a.platform_swing(n), a.base_from_axis(n),
             a.platform_from_axis(n), status});
    }
    s.tables.push_back(t);
  }
  return {s};
}

// ---------------------------------------------------------------------------------- loads
std::vector<Section> analyseLoads(const Context& c) {
  std::vector<double> elevations = {90 * kDeg, 60 * kDeg, 30 * kDeg, 0.0};
  if (c.options.elevation) elevations = {*c.options.elevation};
  const Pose pose = poseAt(c, c.options.at);
  const Payload& payload = c.geometry.payload;
  Section s;
  s.title = "Actuator loads holding the payload";
  s.notes.push_back("payload " + fmt::format("{:.6g}", payload.mass) +
                    " kg, COM (platform frame) (" +
                    fmt::format("{:.4g}", payload.com_platform.x()) + ", " +
                    fmt::format("{:.4g}", payload.com_platform.y()) + ", " +
                    fmt::format("{:.4g}", payload.com_platform.z()) + ") m; weight " +
                    fmt::format("{:.4g}", payload.mass * 9.80665 / 1e3) + " kN");
  s.notes.push_back(c.options.at ? "pose: " + motionText(*c.options.at) + " from home"
                                 : "pose: home");
  s.notes.push_back(
      "+ = compression (the leg pushes the platform away from the base); elevation 90 deg = "
      "zenith");
  noteLimits(c, pose, s);
  Table t;
  t.title = "leg forces";
  t.columns = {Column::label("leg")};
  std::vector<Vector6d> forces;
  for (double e : elevations) {
    t.columns.push_back(
        Column::number("force_at_" + fmt::format("{:.4g}", e / kDeg) + "deg", "N", 1e-3, "kN", 3));
    forces.push_back(design::legLoads(c.model.actuators.legs, pose, payload, e));
  }
  for (int n = 0; n < 6; ++n) {
    std::vector<Cell> row = {legLabel(n)};
    for (const auto& f : forces) row.push_back(f(n));
    t.add(row);
  }
  for (std::size_t i = 0; i < elevations.size(); ++i) {
    s.notes.push_back("elevation " + fmt::format("{:.4g}", elevations[i] / kDeg) +
                      " deg: max |force| " +
                      fmt::format("{:.4g}", forces[i].cwiseAbs().maxCoeff() / 1e3) + " kN");
  }
  s.tables.push_back(t);
  return {s};
}

// ------------------------------------------------------------------------------ stiffness
std::vector<Section> analyseStiffness(const Context& c) {
  const Pose pose = poseAt(c, c.options.at);
  const Vector6d k = Vector6d::Constant(c.geometry.actuator_axial_stiffness);
  const Matrix6d K = cartesianStiffness(c.model.actuators.legs, pose, k);
  const Matrix6d Kp = design::stiffnessAboutPivot(c.model.actuators.legs, pose, c.model.pivot, k);
  Section s;
  s.title = "Actuator stiffness (legs as ideal struts, paper section 3.3)";
  s.notes.push_back(
      "axial stiffness per actuator " + fmt::format("{:.4g}", c.geometry.actuator_axial_stiffness) +
      " N/m (series combination, paper eq. 4); " +
      (c.options.at ? "pose: " + motionText(*c.options.at) : std::string("pose: home")));
  s.notes.push_back(
      "K = J^T diag(k) J; blocks [N/m, N/rad; N m/m, N m/rad]; symmetric positive definite");
  noteLimits(c, pose, s);
  auto matrixTable = [](const std::string& title, const Matrix6d& M) {
    Table t;
    t.title = title;
    t.columns = {Column::label("row")};
    for (int j = 0; j < 6; ++j)
      t.columns.push_back(Column::number(design::axisName(j), "", 1, "SI", 0));
    const double tiny = 1e-12 * M.cwiseAbs().maxCoeff();  // rounding noise shows as 0
    for (int i = 0; i < 6; ++i) {
      std::vector<Cell> row = {std::string(design::axisName(i))};
      for (int j = 0; j < 6; ++j) row.push_back(std::abs(M(i, j)) < tiny ? 0.0 : M(i, j));
      t.add(row);
    }
    return t;
  };
  s.tables.push_back(
      matrixTable("6x6 stiffness, displacements of the platform origin (retract coordinates)", K));
  s.tables.push_back(
      matrixTable("6x6 stiffness, translations of the pivot and rotations about it", Kp));
  const Vector6d ax = design::axisStiffness(Kp);
  Table a;
  a.title =
      "stiffness about the pivot, one axis loaded alone: 1/(K^-1)_kk (machine output: N/m, N "
      "m/rad)";
  a.columns = {Column::label("axis"), Column::number("stiffness", "", 1e-6, "N/um | N m/urad", 3)};
  for (int i = 0; i < 6; ++i) a.add({std::string(design::axisName(i)), ax(i)});
  s.tables.push_back(a);
  // Sag of the pivot under the payload's weight.
  Table sag;
  sag.title = "deflection of the pivot under the payload weight (elastic legs only)";
  sag.columns = {Column::label("elevation"),
                 Column::number("dx", "m", 1e6, "um", 3),
                 Column::number("dy", "m", 1e6, "um", 3),
                 Column::number("dz", "m", 1e6, "um", 3),
                 Column::number("drx", "rad", 1e6, "urad", 3),
                 Column::number("dry", "rad", 1e6, "urad", 3),
                 Column::number("drz", "rad", 1e6, "urad", 3)};
  const Matrix6d Kinv = K.fullPivLu().inverse();
  for (double e : {90 * kDeg, 0.0}) {
    const Eigen::Vector3d F = c.geometry.payload.mass * gravityAtElevation(e);
    Vector6d w;
    w.head<3>() = F;
    w.tail<3>() = (pose.R() * c.geometry.payload.com_platform).cross(F);
    const Vector6d d = Kinv * w;  // retract: origin displacement, rotation
    Vector6d m;
    const Eigen::Vector3d r = pose.R() * c.model.pivot;  // pivot relative to origin
    m.head<3>() = d.head<3>() + d.tail<3>().cross(r);
    m.tail<3>() = d.tail<3>();
    std::vector<Cell> row = {fmt::format("{:.0f} deg", e / kDeg)};
    for (int i = 0; i < 6; ++i) row.push_back(m(i));
    sag.add(row);
  }
  s.tables.push_back(sag);
  return {s};
}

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
    s.notes.push_back(
        "translations of the platform from home without rotation; limits: strokes, joint angles "
        "(from the mounting axes), leg-to-leg clearance (actuators, sensors, actuator-sensor)");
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
      std::map<std::string, int> kinds;
      for (const auto& p : slice.points) {
        if (p.radius < rmin) {
          rmin = p.radius;
          amin = p.angle;
        }
        if (p.radius > rmax) {
          rmax = p.radius;
          amax = p.angle;
        }
        kinds[p.limited
                  ? std::string(design::limitKindName(p.limit.kind)) + " (" + p.limit.set + ")"
                  : "none"]++;
      }
      s.notes.push_back("boundary radius: min " + fmt::format("{:.2f}", rmin * 1e3) + " mm at " +
                        fmt::format("{:.1f}", amin / kDeg) + " deg, max " +
                        fmt::format("{:.2f}", rmax * 1e3) + " mm at " +
                        fmt::format("{:.1f}", amax / kDeg) + " deg");
      std::string lim = "limiting constraint (rays):";
      for (const auto& [k, n] : kinds) lim += " " + k + " " + std::to_string(n) + ";";
      s.notes.push_back(lim);
    }
    if (!c.options.out_dir.empty()) {
      const WrittenFiles files = writeSliceFiles(slice, plane, c.options.out_dir, c.geometry.name);
      for (const auto& f : files.files) s.notes.push_back("wrote " + f);
      if (!files.note.empty()) s.notes.push_back(files.note);
    }
    const char* second = o.plane == design::SlicePlane::XZ ? "z" : "y";
    Table t;
    t.title = c.options.full_tables
                  ? "boundary"
                  : "boundary (every 15 deg; --csv/--json or --out-dir for every ray)";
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

// --------------------------------------------------------------------------- conditioning
namespace {

struct Noise {
  double condition, position, rotation;
};

Noise poseNoiseOf(const LegSet& legs, const Pose& pose, double sigma) {
#ifdef HEXAPOD_DESIGN_HAVE_VALIDATE
  const PoseNoise n = poseNoise(legs, pose, sigma);
  return {n.condition, n.position_noise_m, n.rotation_noise_rad};
#else
  // Same definition as the kinematics library's poseNoise(): 1-sigma along the worst
  // direction of sigma^2 (J^T J)^-1, position and rotation blocks.
  const Matrix6d J = lengthJacobian(legs, pose);
  const double cond = conditionNumber(J);
  if (!std::isfinite(cond) || cond > 1e14) {
    const double inf = std::numeric_limits<double>::infinity();
    return {cond, inf, inf};
  }
  const Matrix6d C = (J.transpose() * J).inverse();
  const double p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C.topLeftCorner<3, 3>())
                       .eigenvalues()
                       .maxCoeff();
  const double r = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C.bottomRightCorner<3, 3>())
                       .eigenvalues()
                       .maxCoeff();
  return {cond, sigma * std::sqrt(p), sigma * std::sqrt(r)};
#endif
}

}  // namespace

std::vector<Section> analyseConditioning(const Context& c) {
  const double sigma = c.geometry.sensor_noise;
  Section s;
  s.title = "Conditioning: pose uncertainty for the configured sensor noise";
  s.notes.push_back("sensor noise " + fmt::format("{:.4g}", sigma * 1e9) +
                    " nm (1 sigma, independent); pose noise = 1-sigma "
                    "along the worst direction of sigma^2 (J^T J)^-1 (platform origin, rotation)");
  s.notes.push_back(
      std::string("sensor layout: ") +
      (c.geometry.sensors.layout == SensorLayout::Similar ? "similar (the paper's)" : "general"));
#ifdef HEXAPOD_DESIGN_HAVE_VALIDATE
  try {
    validateSensorGeometry(c.geometry.sensors);
    if (c.geometry.sensors.layout == SensorLayout::Similar) {
      s.notes.push_back("cond(Q) of the similar closed form = " +
                        fmt::format("{:.4g}", similarQCondition(c.geometry.sensors.mu,
                                                                c.geometry.sensors.legs.base)));
    }
  } catch (const GeometryError& e) {
    s.notes.push_back(std::string("GEOMETRY REJECTED by the kinematics validation: ") + e.what());
  }
#endif
  Table t;
  t.title = "per pose (rotations about the pivot)";
  t.columns = {Column::label("pose"),
               Column::number("sensor_condition", "", 1, "", 2),
               Column::number("position_noise", "m", 1e9, "nm", 3),
               Column::number("rotation_noise", "rad", 1e9, "nrad", 3),
               Column::number("actuator_condition", "", 1, "", 2),
               Column::label("verdict")};
  int singular = 0;
  const double ratio_bad = 100.0;  // noise more than 100x the sensor noise: unusable
  for (const auto& p : sensitivityPoses(c)) {
    const Pose pose = design::applyMotion(c.model.home, c.model.pivot, p.motion);
    const Noise n = poseNoiseOf(c.model.sensors.legs, pose, sigma);
    const double ca = conditionNumber(lengthJacobian(c.model.actuators.legs, pose));
    std::string verdict = "ok";
    if (!std::isfinite(n.position) || n.condition > 1e8) {
      verdict = "SINGULAR";
      ++singular;
    } else if (sigma > 0 && n.position > ratio_bad * sigma) {
      verdict = "POOR";
    }
    t.add({p.label, n.condition, n.position, n.rotation, ca, verdict});
  }
  s.tables.push_back(t);
  if (singular > 0) {
    s.notes.push_back(
        "WARNING: the sensor layout is singular at " + std::to_string(singular) +
        " of the listed poses (home and pure tilts/yaw for the paper's similar layout): the "
        "sensors cannot measure the pose there and the loop must not be enabled there.");
  }
#ifdef HEXAPOD_DESIGN_HAVE_VALIDATE
  {
    const Conditioning w = evaluateConditioning(c.model.sensors.legs, c.geometry.workspace, sigma);
    const Conditioning wa =
        evaluateConditioning(c.model.actuators.legs, c.geometry.workspace, sigma);
    s.notes.push_back("over the kinematics library's workspace grid (" + std::to_string(w.poses) +
                      " poses): sensors worst cond " + fmt::format("{:.4g}", w.worst_condition) +
                      ", position noise " + fmt::format("{:.4g}", w.position_noise_m * 1e9) +
                      " nm, rotation noise " + fmt::format("{:.4g}", w.rotation_noise_rad * 1e9) +
                      " nrad; actuators worst cond " + fmt::format("{:.4g}", wa.worst_condition));
  }
#endif
  return {s};
}

}  // namespace hexapod::design_tool
