// hexapod-design's command line, parsed in-process through the code main() runs: units are
// required and range-checked, mistakes exit 2 naming the option and what is accepted.
#include "command_line.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace hexapod;
using namespace hexapod::design_tool;

namespace {

struct Result {
  std::optional<int> code;
  std::string out, err;
  Invocation in;
};

Result parse(const std::vector<std::string>& args) {
  Result r;
  std::ostringstream out, err;
  CLI::App app("", "hexapod-design");
  r.code = parseCommandLine(app, r.in, args, {out, err});
  r.out = out.str();
  r.err = err.str();
  return r;
}

constexpr double kDeg = M_PI / 180.0;
const std::string kGeo = "example.pbtxt";  // not opened while parsing

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a bare number is refused with the accepted units", "[design][cli]") {
  const Result r = parse({"loads", kGeo, "--elevation", "30"});
  REQUIRE(r.code == 2);
  CHECK(has(r.err, "--elevation"));
  CHECK(has(r.err, "missing unit"));
  CHECK(has(r.err, "deg"));
  CHECK(has(r.err, "arcsec"));
  CHECK(r.out.empty());

  const Result pose = parse({"joint-angles", kGeo, "--to", "100,0,0,0,0,0"});
  REQUIRE(pose.code == 2);
  CHECK(has(pose.err, "--to"));
  CHECK(has(pose.err, "m, mm, um, nm"));

  const Result res = parse({"reverse-resolution", kGeo, "--sensor-resolution", "5"});
  REQUIRE(res.code == 2);
  CHECK(has(res.err, "--sensor-resolution"));
  CHECK(has(res.err, "nm"));
}

TEST_CASE("quantities with units are taken in SI", "[design][cli]") {
  const Result r = parse({"loads", kGeo, "--elevation", "30deg"});
  REQUIRE_FALSE(r.code);
  CHECK(r.in.analysis == "loads");
  CHECK(r.in.geometry == kGeo);
  REQUIRE(r.in.options.elevation);
  CHECK(*r.in.options.elevation == Approx(30 * kDeg));

  const Result pose = parse({"joint-angles", kGeo, "--to", "100mm,0,0,0,0,5arcsec"});
  REQUIRE_FALSE(pose.code);
  REQUIRE(pose.in.options.to);
  CHECK((*pose.in.options.to)(0) == Approx(0.1));
  CHECK((*pose.in.options.to)(5) == Approx(5.0 / 3600 * kDeg));
  CHECK_FALSE(pose.in.options.from);

  const Result res = parse({"reverse-resolution", kGeo, "--sensor-resolution", "2nm"});
  REQUIRE_FALSE(res.code);
  CHECK(res.in.options.sensor_resolution == Approx(2e-9));
  CHECK(res.in.options.actuator_resolution == Approx(5e-9));  // the default

  const Result loads = parse({"loads", kGeo});
  REQUIRE_FALSE(loads.code);
  CHECK_FALSE(loads.in.options.elevation);  // every default elevation
}

TEST_CASE("a unit of another dimension is refused", "[design][cli]") {
  const Result r = parse({"loads", kGeo, "--elevation", "30mm"});
  REQUIRE(r.code == 2);
  CHECK(has(r.err, "--elevation"));
  CHECK(has(r.err, "'mm' is a length unit"));
  const Result pose = parse({"joint-angles", kGeo, "--to", "0,0,0,10mm,0,0"});
  REQUIRE(pose.code == 2);
  CHECK(has(pose.err, "--to"));
}

TEST_CASE("values out of range are refused with the range", "[design][cli]") {
  const Result r = parse({"loads", kGeo, "--elevation", "100deg"});
  REQUIRE(r.code == 2);
  CHECK(has(r.err, "--elevation"));
  CHECK(has(r.err, "out of range: 0deg to 90deg"));
  CHECK(parse({"loads", kGeo, "--elevation", "-1deg"}).code == 2);
  CHECK_FALSE(parse({"loads", kGeo, "--elevation", "90deg"}).code);

  const Result pose = parse({"joint-angles", kGeo, "--to", "2m,0,0,0,0,0"});
  REQUIRE(pose.code == 2);
  CHECK(has(pose.err, "x must be within +-1 m"));
  CHECK(parse({"workspace", kGeo, "--rays", "3"}).code == 2);
  CHECK(parse({"workspace", kGeo, "--slice", "yz"}).code == 2);
  CHECK(parse({"workspace", kGeo, "--z", "2m"}).code == 2);
  CHECK(parse({"reverse-resolution", kGeo, "--actuator-resolution", "0"}).code == 2);
}

TEST_CASE("misspelt options and analyses are named with the closest one", "[design][cli]") {
  const Result r = parse({"loads", kGeo, "--elevaton", "30deg"});
  REQUIRE(r.code == 2);
  CHECK(has(r.err, "'--elevaton'"));
  CHECK(has(r.err, "did you mean '--elevation'"));

  const Result c = parse({"resolutoin", kGeo});
  REQUIRE(c.code == 2);
  CHECK(has(c.err, "did you mean 'resolution'"));
}

TEST_CASE("an option of another analysis and the old argument order are usage errors",
          "[design][cli]") {
  const Result r = parse({"legs", kGeo, "--elevation", "30deg"});
  REQUIRE(r.code == 2);
  CHECK(has(r.err, "--elevation does not apply to 'legs'; it is an option of loads, all"));
  CHECK(has(r.err, "Run 'hexapod-design legs --help'"));

  const Result old = parse({kGeo, "loads"});
  REQUIRE(old.code == 2);
  CHECK(has(old.err, "the analysis comes first"));
  CHECK(has(old.err, "hexapod-design loads example.pbtxt"));

  CHECK(parse({"loads"}).code == 2);                           // no geometry
  CHECK(parse({}).code == 2);                                  // no analysis
  CHECK(parse({"loads", kGeo, "--json", "--csv"}).code == 2);  // one format
}

TEST_CASE("help and version print on stdout and exit 0", "[design][cli]") {
  const Result top = parse({"--help"});
  REQUIRE(top.code == 0);
  CHECK(top.err.empty());
  for (const auto& [name, help] : analysisNames()) CHECK(has(top.out, name));

  const Result loads = parse({"loads", "--help"});
  REQUIRE(loads.code == 0);
  CHECK(loads.err.empty());
  CHECK(has(loads.out, "--elevation"));
  CHECK(has(loads.out, "0deg to 90deg"));
  CHECK(has(loads.out, "--at"));

  const Result v = parse({"--version"});
  REQUIRE(v.code == 0);
  CHECK(has(v.out, std::string("hexapod-design ") + cli::version()));
}

TEST_CASE("defaults that depend on the analysis", "[design][cli]") {
  const Result w = parse({"workspace", kGeo});
  REQUIRE_FALSE(w.code);
  CHECK(w.in.options.slices == std::vector<std::string>{"xz"});
  CHECK(w.in.options.out_dir == "hexapod-design-out/workspace");
  CHECK(w.in.options.out_dir_is_default);
  CHECK(w.in.format == Format::Text);

  const Result all = parse({"all", kGeo, "--out-dir", "figs", "--json"});
  REQUIRE_FALSE(all.code);
  CHECK(all.in.options.slices == std::vector<std::string>{"xz", "xy"});
  CHECK(all.in.options.out_dir == "figs");
  CHECK_FALSE(all.in.options.out_dir_is_default);
  CHECK(all.in.format == Format::Json);
  CHECK(all.in.options.full_tables);
}
