// Track files: header with units, SI on read, errors at file:line:column.
#include "track_csv.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace hexapod::ctl;
using Catch::Matchers::Contains;

namespace {
std::vector<TrackRow> parse(const std::string& text) {
  std::istringstream in(text);
  return parseTrackCsv(in, "sky.csv");
}
std::string error(const std::string& text) {
  try {
    parse(text);
  } catch (const TrackFileError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("track CSV: units from the header, comments, missing axes are 0", "[hexapodctl]") {
  const auto rows = parse(
      "# a sky-like path\n"
      "t_ms, x_mm, rz_deg, ry_arcsec\n"
      "0, 0, 0, 0\n"
      "\n"
      "50, 1.5, 0.01, 36\n"
      "100 ,3 , 0.02,72\n");
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].t == Approx(0.05));
  CHECK(rows[1].translation[0] == Approx(1.5e-3));
  CHECK(rows[1].translation[1] == 0.0);
  CHECK(rows[2].rotation[2] == Approx(0.02 * M_PI / 180));
  CHECK(rows[2].rotation[1] == Approx(72 * M_PI / (180 * 3600)));

  const auto si = parse(
      "t_s,x_m,y_m,z_m,rx_rad,ry_rad,rz_rad\n0,0,0,0,0,0,0\n0.1,1e-3,2e-3,3e-3,1e-4,2e-4,3e-4\n");
  CHECK(si[1].translation[2] == Approx(3e-3));
  CHECK(si[1].rotation[0] == Approx(1e-4));
}

TEST_CASE("track CSV errors name file, line and column", "[hexapodctl]") {
  CHECK_THAT(error(""), Contains("sky.csv:1:1") && Contains("no header"));
  CHECK_THAT(error("t_s,x\n"), Contains("sky.csv:1:5") && Contains("'x' has no unit"));
  CHECK_THAT(error("t_s,x_ft\n"), Contains("sky.csv:1:5") && Contains("unknown unit 'ft'"));
  CHECK_THAT(error("t_s,q_mm\n"), Contains("unknown column 'q_mm'"));
  CHECK_THAT(error("t_d,x_mm\n"), Contains("unknown unit 'd'") && Contains("a time: s, ms"));
  CHECK_THAT(error("x_mm,y_mm\n0,0\n"), Contains("no time column"));
  CHECK_THAT(error("t_s,x_mm,x_um\n"), Contains("given twice"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n0.1,abc\n"),
             Contains("sky.csv:3:5") && Contains("'abc'") && Contains("x_mm"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n0.1,nan\n"),
             Contains("sky.csv:3:5") && Contains("not a finite number"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n0.1\n"),
             Contains("sky.csv:3:") && Contains("1 fields, the header has 2"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n0.1,1,2\n"), Contains("sky.csv:3:7") && Contains("3 fields"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n0,1\n"),
             Contains("sky.csv:3:1") && Contains("does not increase"));
  CHECK_THAT(error("t_s,x_mm\n-1,0\n0,1\n"), Contains("sky.csv:2:1") && Contains("negative time"));
  CHECK_THAT(error("t_s,x_mm\n0,0\n"), Contains("at least two samples"));
}

TEST_CASE("track CSV: a missing file is an error naming it", "[hexapodctl]") {
  try {
    readTrackCsv("/nonexistent/sky.csv");
    FAIL("no error");
  } catch (const TrackFileError& e) {
    CHECK_THAT(std::string(e.what()), Contains("/nonexistent/sky.csv") && Contains("cannot open"));
  }
}
