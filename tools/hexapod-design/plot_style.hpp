#pragma once
// How the design plots show constraints: one fixed colour and marker per constraint, whatever
// else a plot contains, so that two plots (or two designs) can be compared at a glance, and the
// limit values each constraint stands for, for legends and captions. Actuators are warm
// colours with round markers, sensors cool colours with triangles.
#include "hexapod/design/feasibility.hpp"

#include <array>
#include <string>
#include <vector>

namespace hexapod::design_tool {

enum class Constraint {
  ActuatorStroke,
  ActuatorJointAngle,
  SensorStroke,
  SensorJointAngle,
  Clearance,  ///< leg-to-leg, any pair of sets
  None,       ///< the ray is still feasible at the search radius
};

/// Every constraint, in legend order.
inline constexpr std::array<Constraint, 6> kConstraints = {
    Constraint::ActuatorStroke,   Constraint::ActuatorJointAngle, Constraint::SensorStroke,
    Constraint::SensorJointAngle, Constraint::Clearance,          Constraint::None};

/// The constraint a violation belongs to (its kind and leg set).
Constraint constraintOf(const design::Violation& v);

struct ConstraintStyle {
  const char* name;        ///< "actuator stroke"
  const char* colour;      ///< "#rrggbb"
  int gnuplot_point;       ///< gnuplot point type
  const char* mpl_marker;  ///< matplotlib marker
  bool hollow;             ///< open marker (joint angles), as gnuplot_point draws it
};

/// The fixed style of a constraint.
ConstraintStyle styleOf(Constraint c);

/// The limit values behind a constraint in display units, e.g. "1150.0 to 1450.0 mm",
/// "base 25.0 deg, platform 25.0 deg", "leg diameters actuator 80.0 mm, sensor 40.0 mm"; ""
/// for Constraint::None.
std::string limitText(Constraint c, const design::DesignModel& model);

/// Legend entry for the rays a constraint stops: "actuator stroke (1150.0 to 1450.0 mm): 24 rays".
std::string legendEntry(Constraint c, const design::DesignModel& model, int rays);

/// Caption lines listing every limit of the model (present in the plot or not).
std::vector<std::string> captionLines(const design::DesignModel& model);

}  // namespace hexapod::design_tool
