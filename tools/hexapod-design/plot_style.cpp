#include "plot_style.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hexapod::design_tool {
namespace {

constexpr double kDeg = M_PI / 180.0;

const design::LegSetModel* setOf(Constraint c, const design::DesignModel& m) {
  switch (c) {
    case Constraint::ActuatorStroke:
    case Constraint::ActuatorJointAngle:
      return &m.actuators;
    case Constraint::SensorStroke:
    case Constraint::SensorJointAngle:
      return &m.sensors;
    default:
      return nullptr;
  }
}

std::string strokeText(const design::LegSetModel& s) {
  const bool lo = s.min_length > 0, hi = std::isfinite(s.max_length);
  if (lo && hi) return fmt::format("{:.1f} to {:.1f} mm", s.min_length * 1e3, s.max_length * 1e3);
  if (lo) return fmt::format("at least {:.1f} mm", s.min_length * 1e3);
  if (hi) return fmt::format("at most {:.1f} mm", s.max_length * 1e3);
  return "none";
}

std::string angleText(double a) {
  return a >= M_PI ? std::string("none") : fmt::format("{:.2f} deg", a / kDeg);
}

}  // namespace

Constraint constraintOf(const design::Violation& v) {
  const bool sensor = v.set == "sensor";
  switch (v.kind) {
    case design::LimitKind::StrokeMin:
    case design::LimitKind::StrokeMax:
      return sensor ? Constraint::SensorStroke : Constraint::ActuatorStroke;
    case design::LimitKind::BaseJointAngle:
    case design::LimitKind::PlatformJointAngle:
      return sensor ? Constraint::SensorJointAngle : Constraint::ActuatorJointAngle;
    case design::LimitKind::Clearance:
      return Constraint::Clearance;
  }
  return Constraint::None;
}

ConstraintStyle styleOf(Constraint c) {
  // Okabe-Ito colours (distinguishable with the common colour-vision deficiencies).
  switch (c) {
    case Constraint::ActuatorStroke:
      return {"actuator stroke", "#d55e00", 7, "o", false};
    case Constraint::ActuatorJointAngle:
      return {"actuator joint angle", "#e69f00", 6, "o", true};
    case Constraint::SensorStroke:
      return {"sensor stroke", "#0072b2", 9, "^", false};
    case Constraint::SensorJointAngle:
      return {"sensor joint angle", "#56b4e9", 8, "^", true};
    case Constraint::Clearance:
      return {"leg clearance", "#009e73", 5, "s", false};
    case Constraint::None:
      break;
  }
  return {"not limited within the search radius", "#999999", 1, "+", false};
}

std::string limitText(Constraint c, const design::DesignModel& m) {
  switch (c) {
    case Constraint::ActuatorStroke:
    case Constraint::SensorStroke:
      return strokeText(*setOf(c, m));
    case Constraint::ActuatorJointAngle:
    case Constraint::SensorJointAngle: {
      const design::LegSetModel& s = *setOf(c, m);
      return "base " + angleText(s.max_base_joint_angle) + ", platform " +
             angleText(s.max_platform_joint_angle);
    }
    case Constraint::Clearance:
      return fmt::format("leg diameters actuator {:.1f} mm, sensor {:.1f} mm",
                         m.actuators.leg_diameter * 1e3, m.sensors.leg_diameter * 1e3);
    case Constraint::None:
      break;
  }
  return "";
}

std::string legendEntry(Constraint c, const design::DesignModel& m, int rays) {
  const std::string limits = limitText(c, m);
  return fmt::format("{}{}: {} ray{}", styleOf(c).name, limits.empty() ? "" : " (" + limits + ")",
                     rays, rays == 1 ? "" : "s");
}

std::vector<std::string> captionLines(const design::DesignModel& m) {
  auto set = [&](const char* name, Constraint stroke, Constraint joint) {
    return fmt::format("{}: stroke {}; joint angles {}", name, limitText(stroke, m),
                       limitText(joint, m));
  };
  return {set("actuators", Constraint::ActuatorStroke, Constraint::ActuatorJointAngle),
          set("sensors", Constraint::SensorStroke, Constraint::SensorJointAngle),
          "clearance between any two legs: " + limitText(Constraint::Clearance, m)};
}

}  // namespace hexapod::design_tool
