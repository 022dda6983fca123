// Geometry files and the text-format loader: the bundled files load; broken ones give
// "<file>:<line>:<col>: <field>: <what>" errors pointing at the right line.
#include "hexapod/config/geometry.pb.h"
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <catch2/catch.hpp>

#include "../support/marker_line.hpp"

#include <fstream>
#include <sstream>

using namespace hexapod;

namespace {

const std::string kRoot = HEXAPOD_SOURCE_DIR;
std::string fixture(const std::string& name) {
  return kRoot + "/tests/unit/config/fixtures/" + name;
}

using test::lineOf;

ConfigError loadError(const std::string& path) {
  try {
    loadGeometry(path);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError for " << path);
  return ConfigError("", "");
}

}  // namespace

TEST_CASE("example geometry loads with the documented numbers", "[config]") {
  const HexapodGeometry g = loadGeometry(kRoot + "/deploy/geometry/example.pbtxt");
  CHECK(g.name == "example");
  CHECK(g.sensors.layout == SensorLayout::General);
  CHECK(g.home.position.isApprox(Eigen::Vector3d(0, 0, 1.0)));
  CHECK(g.payload.mass == 5000);
  CHECK(g.payload.com_platform.isApprox(Eigen::Vector3d(0, 0, 0.5)));
  CHECK(g.payload.inertia_com(2, 2) == 2500);
  CHECK(g.pivot.isApprox(Eigen::Vector3d(0, 0, 0.5)));
  CHECK(g.limits.actuators.leg_diameter == Approx(0.12));
  CHECK(g.actuator_axial_stiffness == 2e8);
  CHECK(g.sensor_noise == 5e-9);
  const Vector6d la = legLengths(g.actuators, g.home);
  const Vector6d ls = legLengths(g.sensors.legs, g.home);
  for (int n = 0; n < 6; ++n) {
    CHECK(la(n) == Approx(1.17447).epsilon(1e-4));
    // Crossed pairs on two radii: even sensors 1.1/0.8 m, odd ones 1.0/0.7 m.
    CHECK(ls(n) == Approx(n % 2 == 0 ? 1.40357 : 1.33791).epsilon(1e-4));
    // Default mounting axes are the home leg directions.
    CHECK(g.actuator_axes.base[n].isApprox(legDirections(g.actuators, g.home).col(n)));
  }
  CHECK(conditionNumber(lengthJacobian(g.actuators, g.home)) == Approx(2.4).margin(0.1));
}

TEST_CASE("paper_similar geometry loads as a similar layout", "[config]") {
  const HexapodGeometry g = loadGeometry(kRoot + "/deploy/geometry/paper_similar.pbtxt");
  CHECK(g.sensors.layout == SensorLayout::Similar);
  CHECK(g.sensors.mu == 0.7);
  for (int n = 0; n < 6; ++n) {
    CHECK(g.sensors.legs.platform[n].isApprox(0.7 * g.sensors.legs.base[n]));
    CHECK(g.sensors.legs.base[n].z() == 0);
  }
}

TEST_CASE("semantic errors name file, line and field", "[config]") {
  struct Case {
    const char* file;
    const char* field;
    const char* text;  // part of the reason
  };
  const Case cases[] = {
      {"bad_mass.pbtxt", "payload.mass_kg", "must be > 0"},
      {"bad_stroke.pbtxt", "limits.actuators.max_length_m", "min_length_m"},
      {"nan_joint.pbtxt", "sensors.general.base_joints[1].y", "finite"},
      {"home_outside_stroke.pbtxt", "limits.actuators.min_length_m", "below min_length_m"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const std::string path = fixture(c.file);
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.file() == path);
    CHECK(e.field() == c.field);
    CHECK(e.line() == lineOf(path, "<- broken"));
    CHECK(e.column() > 0);
    CHECK(e.reason().find(c.text) != std::string::npos);
    const std::string prefix = path + ":" + std::to_string(e.line()) + ":" +
                               std::to_string(e.column()) + ": " + c.field + ": ";
    CHECK(std::string(e.what()).rfind(prefix, 0) == 0);
  }
}

TEST_CASE("syntax errors and unknown fields name file, line and field", "[config]") {
  {
    const std::string path = fixture("unknown_field.pbtxt");
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.line() == lineOf(path, "<- broken"));
    CHECK(e.field() == "payload.mass_kgs");
    CHECK(e.reason().find("mass_kgs") != std::string::npos);
  }
  {
    const std::string path = fixture("syntax_error.pbtxt");
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.line() == lineOf(path, "<- broken"));
    CHECK(e.field() == "limits.actuators.max_length_m");
  }
}

TEST_CASE("missing content names the field and the enclosing message", "[config]") {
  {
    const std::string path = fixture("five_joints.pbtxt");
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.field() == "actuators.platform_joints");
    CHECK(e.reason().find("exactly 6") != std::string::npos);
    CHECK(e.line() == lineOf(path, "platform_joints {"));  // the first of them
  }
  {
    const std::string path = fixture("missing_payload.pbtxt");
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.field() == "payload");
    CHECK(e.reason().find("missing") != std::string::npos);
  }
  {
    const std::string path = fixture("coincident_joints.pbtxt");
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.field() == "actuators");
    CHECK(e.line() == lineOf(path, "actuators {"));
    CHECK(e.reason().find("coincide") != std::string::npos);
  }
}

TEST_CASE("a missing file is a clear error", "[config]") {
  const ConfigError e = loadError("/nonexistent/geometry.pbtxt");
  CHECK(std::string(e.what()).find("/nonexistent/geometry.pbtxt") != std::string::npos);
  CHECK(std::string(e.what()).find("cannot open") != std::string::npos);
}

TEST_CASE("generic loader: paths with indices and lists", "[config]") {
  const std::string text =
      "# comment\n"
      "actuators {\n"
      "  base_joints: [ { x: 1 }, { x: 2 },\n"
      "    { x: 3 y: oops } ]\n"
      "}\n";
  config::HexapodGeometry msg;
  try {
    parseTextProto(text, "inline.pbtxt", msg);
    FAIL("no error");
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.line() == 4);
    CHECK(e.field() == "actuators.base_joints[2].y");
  }
  const std::string good =
      "actuators {\n"
      "  base_joints { x: 1 }\n"
      "  base_joints {\n"
      "    x: 2\n"
      "  }\n"
      "}\n"
      "payload { mass_kg: 3 }\n";
  auto where = parseTextProto(good, "good.pbtxt", msg);
  CHECK(where.locate("actuators.base_joints[1].x").line == 4);
  CHECK(where.locate("actuators.base_joints[1]").line == 3);
  CHECK(where.locate("payload.mass_kg").line == 7);
  CHECK(where.locate("payload.mass_kg").column == 11);
  CHECK(where.locate("payload.com_m.x").line == 7);   // not written: the enclosing message
  CHECK(where.locate("limits.actuators").line == 0);  // nothing on the path written
  CHECK_THROWS_AS(where.locate("payload.nope"), std::invalid_argument);
}

TEST_CASE("a similar layout with its base joints on one circle is rejected with cond(Q)",
          "[config]") {
  const std::string path = fixture("similar_on_circle.pbtxt");
  const ConfigError e = loadError(path);
  INFO(e.what());
  CHECK(e.field() == "sensors.similar.base_joints");
  CHECK(e.line() == lineOf(path, "<- broken"));
  CHECK(e.reason().find('Q') != std::string::npos);
}

TEST_CASE("home pose as a quaternion; a non-unit quaternion is an error on its line", "[config]") {
  std::ifstream in(kRoot + "/deploy/geometry/example.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string example = ss.str();
  const std::string fixed = "  fixed_axes { rx_rad: 0 ry_rad: 0 rz_rad: 0 }\n";
  REQUIRE(example.find(fixed) != std::string::npos);
  auto withHome = [&](const std::string& rotation) {
    std::string text = example;
    text.replace(text.find(fixed), fixed.size(), rotation);
    return text;
  };
  {
    // 10 mrad about X: w = cos(0.005), x = sin(0.005).
    const std::string text =
        withHome("  quaternion { w: 0.999987500026 x: 0.004999979167 y: 0 z: 0 }\n");
    config::HexapodGeometry msg;
    auto where = parseTextProto(text, "q.pbtxt", msg);
    const HexapodGeometry g = geometryFromMessage(msg, where);
    CHECK(toFixedXYZ(g.home.rotation).rx == Approx(0.01).epsilon(1e-9));
  }
  {
    const std::string text = withHome("  quaternion { w: 0.9 x: 0 y: 0 z: 0 }\n");
    config::HexapodGeometry msg;
    auto where = parseTextProto(text, "q.pbtxt", msg);
    try {
      geometryFromMessage(msg, where);
      FAIL("no error");
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.field() == "home.quaternion");
      CHECK(e.reason().find("unit quaternion") != std::string::npos);
      CHECK(e.line() > 0);
    }
  }
}

TEST_CASE("every bundled geometry loads", "[config]") {
  for (const char* name : {"example", "paper_similar", "paper_100mm"}) {
    INFO(name);
    const HexapodGeometry g = loadGeometry(kRoot + "/deploy/geometry/" + name + ".pbtxt");
    CHECK(g.name == name);
  }
  const HexapodGeometry p = loadGeometry(kRoot + "/deploy/geometry/paper_100mm.pbtxt");
  const Vector6d l = legLengths(p.actuators, p.home);
  for (int n = 0; n < 6; ++n) CHECK(l(n) == Approx(0.100).epsilon(1e-6));  // "nominally 100 mm"
}

TEST_CASE("the example's thermal and wind blocks load; bad values name their field",
          "[config][precision]") {
  const HexapodGeometry g = loadGeometry(kRoot + "/deploy/geometry/example.pbtxt");
  CHECK(g.thermal.reference_temperature == Approx(293.15));
  CHECK(g.thermal.actuator_expansion == Approx(1.2e-5));
  CHECK(g.thermal.sensor_bar_expansion == Approx(1.2e-6));
  CHECK(g.thermal.temperature_error == Approx(0.1));
  CHECK(g.wind.enabled());
  CHECK(g.wind.force_rms.x() == Approx(15));
  CHECK(g.wind.length_scale == Approx(20));
  std::ifstream in(kRoot + "/deploy/geometry/example.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string example = ss.str();
  auto errorOf = [&](const std::string& from, const std::string& to) {
    std::string text = example;
    REQUIRE(text.find(from) != std::string::npos);
    text.replace(text.find(from), from.size(), to);
    config::HexapodGeometry msg;
    auto where = parseTextProto(text, "t.pbtxt", msg);
    try {
      geometryFromMessage(msg, where);
    } catch (const ConfigError& e) {
      CHECK(e.line() > 0);
      return e.field();
    }
    return std::string("no error");
  };
  CHECK(errorOf("sensor_bar_expansion_per_k: 1.2e-6", "sensor_bar_expansion_per_k: 0.01") ==
        "thermal.sensor_bar_expansion_per_k");
  CHECK(errorOf("reference_temperature_k: 293.15", "reference_temperature_k: -3") ==
        "thermal.reference_temperature_k");
  CHECK(errorOf("temperature_error_k: 0.1", "temperature_error_k: -0.1") ==
        "thermal.temperature_error_k");
  CHECK(errorOf("max_frequency_hz: 20", "max_frequency_hz: 0.001") == "wind.max_frequency_hz");
  CHECK(errorOf("force_rms_n { x: 15", "force_rms_n { x: -15") == "wind.force_rms_n");
}

TEST_CASE("loadTextProtoPart reads the fields its schema knows and skips the rest", "[config]") {
  // The `common` block of any service's config is read this way (dds::configuredCpus,
  // hexapod-gen-unit): the unknown fields are skipped, errors still name the file and line.
  {
    config::HexapodGeometry msg;
    loadTextProtoPart(fixture("unknown_field.pbtxt"), msg);
    CHECK_FALSE(msg.name().empty());
    CHECK_THROWS_AS(loadTextProto(fixture("unknown_field.pbtxt"), msg), ConfigError);
  }
  {
    const std::string path = fixture("syntax_error.pbtxt");
    config::HexapodGeometry msg;
    try {
      loadTextProtoPart(path, msg);
      FAIL("a syntax error was accepted");
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.line() == lineOf(path, "<- broken"));
    }
  }
  config::HexapodGeometry msg;
  CHECK_THROWS_AS(loadTextProtoPart("/nonexistent/service.pbtxt", msg), ConfigError);
}
