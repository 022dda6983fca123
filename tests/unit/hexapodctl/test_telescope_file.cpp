// Telescope files (hexapodctl telescope play): header with units, SI on read, interpolation,
// errors at file:line:column naming the column; the shipped examples parse.
#include "telescope_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace hexapod::ctl;
using Catch::Matchers::Contains;

namespace {
constexpr double kDeg = M_PI / 180;
std::vector<TelescopeKeyframe> parse(const std::string& text) {
  std::istringstream in(text);
  return parseTelescopeCsv(in, "night.csv");
}
std::string error(const std::string& text) {
  try {
    parse(text);
  } catch (const TelescopeFileError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("telescope CSV: units from the header, defaults, comments", "[hexapodctl][telescope]") {
  const auto f = parse(
      "# a slew\n"
      "t_min, el_deg, structure_degC, exposing\n"
      "0, 90, 20, 0\n"
      "\n"
      "0.5, 30, 10, 1\n");
  REQUIRE(f.size() == 2);
  CHECK(f[1].t == Approx(30));
  CHECK(f[1].elevation == Approx(30 * kDeg));
  CHECK(f[1].structure_temperature == Approx(283.15));
  CHECK(f[1].ambient_temperature == Approx(283.15));  // no column: the structure's
  CHECK(f[0].azimuth == 0);
  CHECK(f[1].exposing);
  const auto g = parse("t_s,el_rad,ambient_K\n0,1.0,280\n");
  REQUIRE(g.size() == 1);
  CHECK(g[0].structure_temperature == Approx(293.15));
  CHECK(g[0].ambient_temperature == Approx(280));
}

TEST_CASE("telescope CSV: linear between keyframes, exposing held from the one before",
          "[hexapodctl][telescope]") {
  const auto f = parse(
      "t_s, el_deg, structure_K, exposing\n"
      "0, 90, 293, 0\n"
      "10, 70, 283, 1\n"
      "20, 70, 283, 0\n");
  auto at = telescopeAt(f, 2.5);
  CHECK(at.elevation == Approx(85 * kDeg));
  CHECK(at.structure_temperature == Approx(290.5));
  CHECK_FALSE(at.exposing);
  at = telescopeAt(f, 10);
  CHECK(at.elevation == Approx(70 * kDeg));
  CHECK(at.exposing);
  CHECK(telescopeAt(f, 19.9).exposing);
  CHECK_FALSE(telescopeAt(f, 25).exposing);  // after the last: the last
  CHECK(telescopeAt(f, -1).elevation == Approx(90 * kDeg));
}

TEST_CASE("telescope CSV: errors name file, line, column and the column's name",
          "[hexapodctl][telescope]") {
  CHECK_THAT(error("t_s, el_deg\n0, ninety\n"),
             Contains("night.csv:2:4: 'ninety' is not a finite number (column el_deg)"));
  CHECK_THAT(error("t_s, el_deg\n0, 95\n"),
             Contains("night.csv:2:4: elevation 95 outside 0..90 deg"));
  CHECK_THAT(error("t_s, el_deg, exposing\n0, 45, yes\n"),
             Contains("night.csv:2:8: 'yes' is not 0 or 1 (column exposing)"));
  CHECK_THAT(error("t_s, el_deg\n1, 45\n1, 45\n"),
             Contains("night.csv:3:1: time does not increase"));
  CHECK_THAT(
      error("t_s, el_deg, structure_F\n"),
      Contains("night.csv:1:14: column 'structure_F': unknown unit 'F' (a temperature: K, degC)"));
  CHECK_THAT(error("t_s, el_deg, structure_K\n0, 45, 20\n"), Contains("outside 150..350 K"));
  CHECK_THAT(error("t_s, elevation\n"), Contains("unknown column 'elevation'"));
  CHECK_THAT(error("t_s, az_deg\n"), Contains("no elevation column"));
  CHECK_THAT(error("t, el_deg\n"), Contains("column 't' has no unit"));
  CHECK_THAT(error("t_s, el_deg\n0, 45, 3\n"), Contains("3 fields, the header has 2"));
  CHECK_THAT(error("# nothing\n"), Contains("empty file"));
  CHECK_THAT(error("t_s, el_deg\n"), Contains("no keyframe"));
  try {
    readTelescopeCsv("/nonexistent/file.csv");
    FAIL("no error");
  } catch (const TelescopeFileError& e) {
    CHECK_THAT(std::string(e.what()), Contains("cannot open"));
  }
}

TEST_CASE("telescope CSV: the shipped examples parse", "[hexapodctl][telescope]") {
  const std::string dir = std::string(HEXAPOD_SOURCE_DIR) + "/deploy/telescope/";
  const auto slew = readTelescopeCsv(dir + "slew_90_20.csv");
  CHECK(slew.front().elevation == Approx(90 * kDeg));
  CHECK(slew.back().elevation == Approx(20 * kDeg));
  // 2 deg/s through the slew.
  CHECK((telescopeAt(slew, 10).elevation - telescopeAt(slew, 11).elevation) == Approx(2 * kDeg));
  const auto night = readTelescopeCsv(dir + "night_cooling.csv");
  CHECK(night.back().t == Approx(3600));
  CHECK(night.front().structure_temperature - night.back().structure_temperature ==
        Approx(10).margin(1e-3));
  const auto exp = readTelescopeCsv(dir + "exposures.csv");
  int exposures = 0;
  for (std::size_t i = 1; i < exp.size(); ++i) exposures += exp[i].exposing && !exp[i - 1].exposing;
  CHECK(exposures == 3);
}
