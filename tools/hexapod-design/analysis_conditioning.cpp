// The conditioning analysis: pose noise from the sensor noise, per pose and over the workspace.
#include "analysis_support.hpp"

#include "hexapod/kinematics/inverse.hpp"

#if __has_include("hexapod/kinematics/validate.hpp")
#include "hexapod/kinematics/validate.hpp"
#define HEXAPOD_DESIGN_HAVE_VALIDATE 1
#endif

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <limits>

namespace hexapod::design_tool {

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
