// hexapod-design's plot styles and captions: a constraint's colour depends on the constraint
// alone, and the legends and captions carry the limit values.
#include "example_model.hpp"
#include "plot_style.hpp"
#include "workspace_output.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

using namespace hexapod;
using namespace hexapod::design_tool;

namespace {

design::Violation violation(design::LimitKind kind, const std::string& set) {
  design::Violation v;
  v.kind = kind;
  v.set = set;
  v.leg = 1;
  return v;
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A slice whose rays are limited by the given constraints, one ray each.
design::Slice sliceOf(const std::vector<design::Violation>& limits) {
  design::Slice s;
  double a = 0;
  for (const auto& v : limits) {
    design::SlicePoint p;
    p.angle = a;
    p.radius = 0.3;
    p.u = 0.3 * std::cos(a);
    p.v = 0.3 * std::sin(a);
    p.limited = true;
    p.limit = v;
    s.points.push_back(p);
    a += 0.5;
  }
  return s;
}

// The line of a gnuplot script that plots a data block with the given legend text.
std::string colourInScript(const std::string& script, const std::string& legend) {
  const auto at = script.find(legend);
  REQUIRE(at != std::string::npos);
  const auto rgb = script.rfind("lc rgb '", at);
  REQUIRE(rgb != std::string::npos);
  return script.substr(rgb + 8, 7);
}

}  // namespace

TEST_CASE("constraintOf: kind and leg set decide the constraint", "[design][plot]") {
  using K = design::LimitKind;
  CHECK(constraintOf(violation(K::StrokeMin, "actuator")) == Constraint::ActuatorStroke);
  CHECK(constraintOf(violation(K::StrokeMax, "actuator")) == Constraint::ActuatorStroke);
  CHECK(constraintOf(violation(K::StrokeMin, "sensor")) == Constraint::SensorStroke);
  CHECK(constraintOf(violation(K::StrokeMax, "sensor")) == Constraint::SensorStroke);
  CHECK(constraintOf(violation(K::BaseJointAngle, "actuator")) == Constraint::ActuatorJointAngle);
  CHECK(constraintOf(violation(K::PlatformJointAngle, "sensor")) == Constraint::SensorJointAngle);
  auto clearance = violation(K::Clearance, "actuator");
  clearance.other_set = "sensor";
  CHECK(constraintOf(clearance) == Constraint::Clearance);
  CHECK(constraintOf(violation(K::Clearance, "sensor")) == Constraint::Clearance);
}

TEST_CASE("styleOf: one distinct colour per constraint, sensors marked apart", "[design][plot]") {
  std::set<std::string> colours, names;
  for (Constraint c : kConstraints) {
    colours.insert(styleOf(c).colour);
    names.insert(styleOf(c).name);
  }
  CHECK(colours.size() == kConstraints.size());
  CHECK(names.size() == kConstraints.size());
  // The fixed colours the docs describe (docs/design-tools.md, "Plots").
  CHECK(std::string(styleOf(Constraint::ActuatorStroke).colour) == "#d55e00");
  CHECK(std::string(styleOf(Constraint::SensorStroke).colour) == "#0072b2");
  CHECK(std::string(styleOf(Constraint::Clearance).colour) == "#009e73");
  // Sensor strokes differ from actuator strokes in marker too (readable in grey).
  CHECK(styleOf(Constraint::ActuatorStroke).gnuplot_point !=
        styleOf(Constraint::SensorStroke).gnuplot_point);
  CHECK(std::string(styleOf(Constraint::ActuatorStroke).mpl_marker) !=
        styleOf(Constraint::SensorStroke).mpl_marker);
  CHECK(std::string(styleOf(Constraint::SensorStroke).name) == "sensor stroke");
  // Joint angles: the hue of their leg set, open markers.
  CHECK(styleOf(Constraint::ActuatorJointAngle).hollow);
  CHECK(styleOf(Constraint::SensorJointAngle).hollow);
  CHECK_FALSE(styleOf(Constraint::ActuatorStroke).hollow);
}

TEST_CASE("limit texts, legends and captions carry the limit values", "[design][plot]") {
  design::DesignModel m = test::exampleModel();
  m.actuators.min_length = 1.15;
  m.actuators.max_length = 1.45;
  m.actuators.max_base_joint_angle = 25 * M_PI / 180;
  m.actuators.max_platform_joint_angle = 30 * M_PI / 180;
  m.actuators.leg_diameter = 0.08;
  m.sensors.leg_diameter = 0.04;
  CHECK(limitText(Constraint::ActuatorStroke, m) == "1150.0 to 1450.0 mm");
  CHECK(limitText(Constraint::ActuatorJointAngle, m) == "base 25.00 deg, platform 30.00 deg");
  CHECK(limitText(Constraint::Clearance, m) == "leg diameters actuator 80.0 mm, sensor 40.0 mm");
  CHECK(limitText(Constraint::None, m).empty());
  CHECK(legendEntry(Constraint::ActuatorStroke, m, 24) ==
        "actuator stroke (1150.0 to 1450.0 mm): 24 rays");
  CHECK(legendEntry(Constraint::None, m, 1) == "not limited within the search radius: 1 ray");

  m.sensors.min_length = 0;  // no lower stroke limit
  m.sensors.max_length = 1.6;
  m.sensors.max_base_joint_angle = M_PI;  // unlimited
  CHECK(limitText(Constraint::SensorStroke, m) == "at most 1600.0 mm");
  CHECK(limitText(Constraint::SensorJointAngle, m).find("base none") != std::string::npos);

  const auto caption = captionLines(m);
  REQUIRE(caption.size() == 3);
  CHECK(caption[0] ==
        "actuators: stroke 1150.0 to 1450.0 mm; joint angles base 25.00 deg, platform 30.00 deg");
  CHECK(caption[1].rfind("sensors: stroke at most 1600.0 mm; joint angles base none", 0) == 0);
  CHECK(caption[2] ==
        "clearance between any two legs: leg diameters actuator 80.0 mm, sensor 40.0 mm");
}

TEST_CASE("plot scripts: a constraint keeps its colour whatever else is present",
          "[design][plot]") {
  const design::DesignModel m = test::exampleModel();
  using K = design::LimitKind;
  const auto dir =
      std::filesystem::temp_directory_path() / ("test_plot_style_" + std::to_string(::getpid()));
  const design::Slice one = sliceOf({violation(K::StrokeMax, "actuator")});
  const design::Slice many =
      sliceOf({violation(K::Clearance, "sensor"), violation(K::StrokeMin, "sensor"),
               violation(K::BaseJointAngle, "actuator"), violation(K::StrokeMax, "actuator")});
  writeSliceFiles(one, "xz", (dir / "one").string(), "test", m);
  writeSliceFiles(many, "xz", (dir / "many").string(), "test", m);
  const std::string a = readFile(dir / "one" / "workspace_xz.gp");
  const std::string b = readFile(dir / "many" / "workspace_xz.gp");
  const std::string stroke = "limited by " + legendEntry(Constraint::ActuatorStroke, m, 1);
  CHECK(colourInScript(a, stroke) == "#d55e00");
  CHECK(colourInScript(b, stroke) == "#d55e00");
  CHECK(colourInScript(b, "limited by sensor stroke") == "#0072b2");
  CHECK(colourInScript(b, "limited by leg clearance") == "#009e73");
  CHECK(colourInScript(b, "limited by actuator joint angle") == "#e69f00");
  // The caption (title) lists every limit, also those no ray reached.
  for (const auto& line : captionLines(m)) {
    CHECK(a.find(line) != std::string::npos);
  }
  // Outputs are named relative to the script: the same script wherever it was written.
  CHECK(a.find(dir.string()) == std::string::npos);
  CHECK(a.find("set output 'workspace_xz.png'") != std::string::npos);
  std::filesystem::remove_all(dir);
}
