// hexapodctl's command line: units to SI, usage errors that name the token.
#include "args.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod::ctl;
using Catch::Matchers::Contains;

namespace {
Options parse(std::vector<std::string> a) { return parseArgs(a, "7"); }
std::string usageError(std::vector<std::string> a, const char* env = "7") {
  try {
    parseArgs(a, env);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("quantities convert to SI", "[hexapodctl]") {
  CHECK(parseQuantity("10mm", Dimension::Length) == Approx(0.010));
  CHECK(parseQuantity("-2.5um", Dimension::Length) == Approx(-2.5e-6));
  CHECK(parseQuantity("+1.5e-3m", Dimension::Length) == Approx(1.5e-3));
  CHECK(parseQuantity("0", Dimension::Length) == 0.0);
  CHECK(parseQuantity("0.5deg", Dimension::Angle) == Approx(0.5 * M_PI / 180));
  CHECK(parseQuantity("3600arcsec", Dimension::Angle) == Approx(M_PI / 180));
  CHECK(parseQuantity("2mrad", Dimension::Angle) == Approx(2e-3));
  CHECK(parseQuantity("7urad", Dimension::Angle) == Approx(7e-6));
  CHECK(parseQuantity("1rad", Dimension::Angle) == 1.0);
  CHECK(parseQuantity("5mm/s", Dimension::Length, 1) == Approx(5e-3));
  CHECK(parseQuantity("20mm/s^2", Dimension::Length, 2) == Approx(20e-3));
  CHECK(parseQuantity("20mm/s2", Dimension::Length, 2) == Approx(20e-3));
  CHECK(parseQuantity("1deg/s^3", Dimension::Angle, 3) == Approx(M_PI / 180));
}

TEST_CASE("bad quantities are usage errors naming the token", "[hexapodctl]") {
  auto err = [](const char* t, Dimension d, int per_s = 0) {
    try {
      parseQuantity(t, d, per_s, std::string("x=") + t);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(err("10", Dimension::Length), Contains("'x=10'") && Contains("missing unit"));
  CHECK_THAT(err("10deg", Dimension::Length), Contains("'deg' is an angle"));
  CHECK_THAT(err("10mm", Dimension::Angle), Contains("'mm' is a length"));
  CHECK_THAT(err("10furlong", Dimension::Length), Contains("unknown unit 'furlong'"));
  CHECK_THAT(err("mm", Dimension::Length), Contains("not a number"));
  CHECK_THAT(err("nanmm", Dimension::Length), Contains("not a finite number"));
  CHECK_THAT(err("infmm", Dimension::Length), Contains("not a finite number"));
  CHECK_THAT(err("1e999mm", Dimension::Length), Contains("not a number"));
  CHECK_THAT(err("5mm", Dimension::Length, 1), Contains("/s"));
  CHECK_THAT(err("5mm/s", Dimension::Length, 2), Contains("/s^2"));
}

TEST_CASE("move: axes with units, absolute or relative", "[hexapodctl]") {
  auto o = parse({"--domain", "12", "move", "x=10mm", "z=-2.5mm", "rx=0.1deg", "rz=36arcsec"});
  CHECK(o.verb == Verb::Move);
  CHECK(o.domain == 12);
  CHECK_FALSE(o.relative);
  CHECK(o.translation[0] == Approx(0.010));
  CHECK(o.translation[1] == 0.0);
  CHECK(o.translation[2] == Approx(-0.0025));
  CHECK(o.rotation[0] == Approx(0.1 * M_PI / 180));
  CHECK(o.rotation[1] == 0.0);
  CHECK(o.rotation[2] == Approx(0.01 * M_PI / 180));
  // options may follow the command
  o = parse({"move", "--relative", "y=1um", "--timeout", "5"});
  CHECK(o.relative);
  CHECK(o.translation[1] == Approx(1e-6));
  CHECK(o.timeout_s == 5.0);
  CHECK(o.domain == 7);  // from the environment

  CHECK_THAT(usageError({"move", "x=10"}), Contains("'x=10'") && Contains("missing unit"));
  CHECK_THAT(usageError({"move", "q=1mm"}), Contains("unknown axis 'q'"));
  CHECK_THAT(usageError({"move", "x=1mm", "x=2mm"}), Contains("given twice"));
  CHECK_THAT(usageError({"move", "10mm"}), Contains("'10mm'"));
  CHECK_THAT(usageError({"move"}), Contains("at least one axis"));
  CHECK_THAT(usageError({"move", "rx=1mm"}), Contains("'mm' is a length"));
}

TEST_CASE("pivot, limits, track, status options", "[hexapodctl]") {
  auto o = parse({"pivot", "0", "-10mm", "0.5m"});
  CHECK(o.verb == Verb::Pivot);
  CHECK(o.pivot[1] == Approx(-0.010));
  CHECK(o.pivot[2] == Approx(0.5));
  CHECK_THAT(usageError({"pivot", "0", "0"}), Contains("X Y Z"));
  CHECK_THAT(usageError({"pivot", "0", "0", "500"}), Contains("'500'") && Contains("missing unit"));

  o = parse({"limits", "vel=5mm/s", "racc=0.1deg/s^2", "wx=100mm", "wrot=2deg"});
  CHECK(o.limits.velocity == Approx(5e-3));
  CHECK(o.limits.rot_acceleration == Approx(0.1 * M_PI / 180));
  CHECK(o.limits.workspace[0] == Approx(0.1));
  CHECK(o.limits.workspace[1] == 0.0);  // 0 keeps the active value
  CHECK(o.limits.workspace_rotation == Approx(2 * M_PI / 180));
  CHECK(o.limits.acceleration == 0.0);
  CHECK_THAT(usageError({"limits", "vel=5mm"}), Contains("'vel=5mm'") && Contains("/s"));
  CHECK_THAT(usageError({"limits", "vel=-5mm/s"}), Contains("negative"));
  CHECK_THAT(usageError({"limits", "speed=5mm/s"}), Contains("unknown limit 'speed'"));

  o = parse({"track", "sky.csv", "--lead", "0.5", "--valid-for", "0"});
  CHECK(o.track_file == "sky.csv");
  CHECK(o.lead_s == 0.5);
  REQUIRE(o.valid_for_s);
  CHECK(*o.valid_for_s == 0.0);

  o = parse({"status", "--watch", "--json", "--count", "3"});
  CHECK(o.watch);
  CHECK(o.json);
  CHECK(o.count == 3);
  CHECK(o.timeout_s == 5.0);  // status waits 5 s unless told
  CHECK_THAT(usageError({"enable", "--watch"}), Contains("--watch does not apply to 'enable'"));
  CHECK_THAT(usageError({"status", "--relative"}), Contains("--relative"));
  CHECK_THAT(usageError({"status", "--count", "0"}), Contains("--count"));
}

TEST_CASE("general usage errors", "[hexapodctl]") {
  CHECK(parse({"--help"}).verb == Verb::Help);
  CHECK(parseArgs({"-h"}, nullptr).verb == Verb::Help);  // help needs no domain
  CHECK_THAT(usageError({}), Contains("no command"));
  CHECK_THAT(usageError({"jump"}), Contains("unknown command 'jump'"));
  CHECK_THAT(usageError({"enable", "--frobnicate"}), Contains("unknown option --frobnicate"));
  CHECK_THAT(usageError({"enable", "now"}), Contains("'now'") && Contains("takes no arguments"));
  CHECK_THAT(usageError({"enable", "--domain"}), Contains("--domain: missing value"));
  CHECK_THAT(usageError({"enable", "--domain", "300"}), Contains("0..232"));
  CHECK_THAT(usageError({"enable", "--domain", "x"}), Contains("not a finite number"));
  CHECK_THAT(usageError({"enable"}, nullptr), Contains("--domain N or set HEXAPOD_DOMAIN"));
  CHECK_THAT(usageError({"enable"}, "abc"), Contains("HEXAPOD_DOMAIN='abc'"));
  CHECK_THAT(usageError({"enable", "--timeout", "0"}), Contains("--timeout"));
  CHECK_THAT(usageError({"enable", "--sender", std::string(33, 's')}), Contains("1..32"));
  CHECK_THAT(usageError({"enable", "--valid-for", "-1"}), Contains("--valid-for"));
}

TEST_CASE("default sender fits the IDL's 32 characters", "[hexapodctl]") {
  CHECK(defaultSender("obs", 42) == "hexapodctl@obs:42");
  const auto s = defaultSender(std::string(60, 'h'), 1234567);
  CHECK(s.size() == 32);
  CHECK(s.rfind(":1234567") == s.size() - 8);
}
