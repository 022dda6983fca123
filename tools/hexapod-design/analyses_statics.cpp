// Static analyses: leg loads holding the payload and the stiffness of the actuator legs.
#include "analysis_support.hpp"

#include "hexapod/design/loads.hpp"
#include "hexapod/design/resolution.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <fmt/format.h>
#include <Eigen/LU>

namespace hexapod::design_tool {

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
  s.notes.emplace_back(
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
    for (const auto& f : forces) row.emplace_back(f(n));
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
  s.notes.emplace_back(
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
      for (int j = 0; j < 6; ++j) row.emplace_back(std::abs(M(i, j)) < tiny ? 0.0 : M(i, j));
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
    for (int i = 0; i < 6; ++i) row.emplace_back(m(i));
    sag.add(row);
  }
  s.tables.push_back(sag);
  return {s};
}

}  // namespace hexapod::design_tool
