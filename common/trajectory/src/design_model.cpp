#include "hexapod/trajectory/design_model.hpp"

namespace hexapod::trajectory {

design::DesignModel designModelOf(const HexapodGeometry& g) {
  design::DesignModel m;
  m.home = g.home;
  m.pivot = g.pivot;
  auto fill = [](design::LegSetModel& s, const char* name, const LegSet& legs,
                 const JointAxes& axes, const LegLimits& l) {
    s.name = name;
    s.legs = legs;
    s.base_axes = axes.base;
    s.platform_axes = axes.platform;
    s.min_length = l.min_length;
    s.max_length = l.max_length;
    s.max_base_joint_angle = l.max_base_joint_angle;
    s.max_platform_joint_angle = l.max_platform_joint_angle;
    s.leg_diameter = l.leg_diameter;
  };
  fill(m.actuators, "actuator", g.actuators, g.actuator_axes, g.limits.actuators);
  fill(m.sensors, "sensor", g.sensors.legs, g.sensor_axes, g.limits.sensors);
  return m;
}

}  // namespace hexapod::trajectory
