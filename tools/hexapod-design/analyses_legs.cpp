// Leg-length analyses: legs at home, resolution, reverse resolution, joint angles.
#include "analysis_support.hpp"

#include "hexapod/design/joint_angles.hpp"
#include "hexapod/design/resolution.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <fmt/format.h>

namespace hexapod::design_tool {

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
  s.notes.emplace_back(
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
      for (int i = 0; i < 6; ++i) row.emplace_back(T(n, i));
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
    s.notes.emplace_back(
        "worst case: every leg off by up to one step with the worst signs, r * sum_n |J^-1(k,n)|;");
    s.notes.emplace_back(
        "1-sigma: independent leg errors of 1-sigma r, r * |row k of J^-1|. J = d lengths / d "
        "motion");
    s.notes.emplace_back(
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
        rw.emplace_back(res.worst_case(i));
        rs.emplace_back(res.one_sigma(i));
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
  s.notes.emplace_back(
      "swing = acos((Lf^2 + L0^2 - D^2) / (2 Lf L0)) (paper eq. 2 with the division it lacks);");
  s.notes.emplace_back(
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

}  // namespace hexapod::design_tool
