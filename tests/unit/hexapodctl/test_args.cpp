// hexapodctl's command line: units to SI, usage errors (exit 2) that name the token or option.
#include "args.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace hexapod::ctl;
using Catch::Matchers::Contains;

namespace {
struct Run {
  std::optional<int> rc;
  Options o;
  std::string out, err;
};
Run run(const std::vector<std::string>& a, const char* env = "7") {
  Run r;
  std::ostringstream out, err;
  r.rc = parseArgs(a, env, r.o, {out, err});
  r.out = out.str();
  r.err = err.str();
  return r;
}
Options parse(const std::vector<std::string>& a) {
  const Run r = run(a);
  INFO(r.err);
  REQUIRE_FALSE(r.rc);
  return r.o;
}
// The message of a usage error (exit 2), or why there was none.
std::string usageError(const std::vector<std::string>& a, const char* env = "7") {
  const Run r = run(a, env);
  if (!r.rc) return "(no error)";
  if (*r.rc != kExitUsage) return "(exit " + std::to_string(*r.rc) + ", not 2)";
  return r.err;
}
}  // namespace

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
  o = parse({"move", "--relative", "y=1um", "--timeout", "5s"});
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
  CHECK_THAT(usageError({"move", "x=5ft"}), Contains("unknown unit 'ft'") && Contains("m, mm"));
  // A negative value is a value, not an option.
  CHECK(parse({"move", "x=-5mm"}).translation[0] == Approx(-0.005));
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

  o = parse({"track", "sky.csv", "--lead", "500ms", "--valid-for", "0"});
  CHECK(o.track_file == "sky.csv");
  CHECK(o.lead_s == 0.5);
  REQUIRE(o.valid_for_s);
  CHECK(*o.valid_for_s == 0.0);

  o = parse({"status", "--watch", "--json", "--count", "3"});
  CHECK(o.watch);
  CHECK(o.json);
  CHECK(o.count == 3);
  CHECK(o.timeout_s == 5.0);  // status waits 5 s unless told
  CHECK_THAT(usageError({"enable", "--watch"}), Contains("--watch"));
  CHECK_THAT(usageError({"status", "--relative"}), Contains("--relative"));
  CHECK_THAT(usageError({"status", "--watch", "--count", "0"}), Contains("--count"));
  CHECK_THAT(usageError({"status", "--count", "2"}), Contains("--count needs --watch"));
  CHECK_THAT(usageError({"status", "--valid-for", "1s"}), Contains("does not apply to 'status'"));
  CHECK_THAT(usageError({"track"}), Contains("file"));
}

TEST_CASE("general usage errors exit 2 naming the option", "[hexapodctl]") {
  CHECK_THAT(usageError({}), Contains("no command given") && Contains("move"));
  CHECK_THAT(usageError({"--domain", "5"}), Contains("no command given"));
  CHECK_THAT(usageError({"jump"}), Contains("jump"));
  CHECK_THAT(usageError({"enable", "--frobnicate"}), Contains("--frobnicate"));
  CHECK_THAT(usageError({"enable", "now"}), Contains("now"));
  CHECK_THAT(usageError({"enable", "--domain"}), Contains("--domain"));
  CHECK_THAT(usageError({"enable", "--domain", "300"}), Contains("0 to 232"));
  CHECK_THAT(usageError({"enable", "--domain", "12a"}), Contains("'12a'"));
  CHECK_THAT(usageError({"enable", "--domain", "-5"}), Contains("'-5'"));
  CHECK_THAT(usageError({"enable"}, nullptr), Contains("--domain N or set HEXAPOD_DOMAIN"));
  CHECK_THAT(usageError({"enable"}, "abc"), Contains("HEXAPOD_DOMAIN='abc'"));
  CHECK_THAT(usageError({"enable", "--timeout", "0"}), Contains("--timeout"));
  CHECK_THAT(usageError({"enable", "--sender", std::string(33, 's')}), Contains("1..32"));
  CHECK_THAT(usageError({"enable", "--valid-for", "-1s"}), Contains("--valid-for"));
}

TEST_CASE("a misspelt option or command is named with the closest valid one", "[hexapodctl]") {
  CHECK_THAT(usageError({"--domian", "5", "enable"}),
             Contains("'--domian'") && Contains("did you mean '--domain'"));
  CHECK_THAT(usageError({"move", "--relativ", "x=1mm"}), Contains("did you mean '--relative'"));
  CHECK_THAT(usageError({"moev", "x=1mm"}), Contains("did you mean 'move'"));
  CHECK_THAT(usageError({"status", "--wacth"}), Contains("did you mean '--watch'"));
}

TEST_CASE("a bare number where a unit is needed is refused with the accepted units",
          "[hexapodctl]") {
  CHECK_THAT(usageError({"enable", "--timeout", "10"}),
             Contains("--timeout") && Contains("missing unit") && Contains("s, ms"));
  CHECK_THAT(usageError({"track", "sky.csv", "--lead", "0.5"}), Contains("missing unit"));
  CHECK_THAT(usageError({"move", "x=10"}), Contains("'x=10'") && Contains("m, mm, um"));
  CHECK_THAT(usageError({"limits", "vel=5"}), Contains("'vel=5'") && Contains("missing unit"));
  CHECK(parse({"enable", "--timeout", "1.5min"}).timeout_s == Approx(90));
  CHECK(parse({"move", "x=0"}).translation[0] == 0.0);  // zero needs no unit
}

TEST_CASE("--help and --version: stdout, exit 0, every option described", "[hexapodctl]") {
  const Run h = run({"--help"}, nullptr);  // help needs no domain
  REQUIRE(h.rc == 0);
  CHECK(h.err.empty());
  for (const char* word :
       {"--domain", "--profile", "--timeout", "--sender", "--valid-for", "--no-wait", "--version",
        "status",   "enable",    "disable",   "move",     "home",        "pivot",     "limits",
        "track",    "stop",      "abort",     "clear",    "exit codes",  "130"})
    CHECK_THAT(h.out, Contains(word));
  CHECK_THAT(h.out, Contains("DDS domain id") && Contains("final acknowledgement"));
  const Run m = run({"move", "--help"}, nullptr);
  REQUIRE(m.rc == 0);
  CHECK_THAT(m.out, Contains("--relative") && Contains("AXIS=VALUE") && Contains("arcsec"));
  const Run s = run({"status", "--help"}, nullptr);
  REQUIRE(s.rc == 0);
  CHECK_THAT(s.out, Contains("--watch") && Contains("--json") && Contains("--count"));
  const Run v = run({"--version"}, nullptr);
  REQUIRE(v.rc == 0);
  CHECK_THAT(v.out, Contains("hexapodctl ") && Contains(hexapod::cli::version()));
}

TEST_CASE("default sender fits the IDL's 32 characters", "[hexapodctl]") {
  CHECK(defaultSender("obs", 42) == "hexapodctl@obs:42");
  const auto s = defaultSender(std::string(60, 'h'), 1234567);
  CHECK(s.size() == 32);
  CHECK(s.rfind(":1234567") == s.size() - 8);
}

TEST_CASE("fault: every kind, channels 1..6 to 0..5, values with units to SI", "[hexapodctl]") {
  auto f = parse({"fault", "sensor", "stuck", "1"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_SENSOR_STUCK);
  CHECK(f.channel == 0);
  f = parse({"fault", "sensor", "drop", "6"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_SENSOR_DROP);
  CHECK(f.channel == 5);
  f = parse({"--domain", "171", "fault", "sensor", "jump", "3", "5um"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_SENSOR_JUMP);
  CHECK(f.channel == 2);
  CHECK(f.value == Approx(5e-6));
  CHECK(parse({"fault", "sensor", "jump", "3", "-0.5mm"}).fault.value == Approx(-5e-4));
  f = parse({"fault", "sensor", "noise", "2", "1um"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_SENSOR_NOISE);
  CHECK(f.value == Approx(1e-6));
  f = parse({"fault", "sensor", "drift", "4", "10um/s"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_SENSOR_DRIFT);
  CHECK(f.value == Approx(1e-5));
  f = parse({"fault", "actuator", "dead", "5"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_ACTUATOR_DEAD);
  CHECK(f.channel == 4);
  f = parse({"fault", "actuator", "saturated", "2", "20kN"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_ACTUATOR_SATURATED);
  CHECK(f.value == Approx(20e3));
  f = parse({"fault", "actuator", "partial", "2", "50%"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_ACTUATOR_PARTIAL);
  CHECK(f.value == Approx(0.5));
  CHECK(parse({"fault", "actuator", "partial", "2", "0.25"}).fault.value == Approx(0.25));
  f = parse({"fault", "clear", "3"}).fault;
  CHECK(f.kind == hexapod::msg::FAULT_NONE);
  CHECK(f.channel == 2);
  CHECK(parse({"fault", "clear", "all"}).fault.channel == 6);
  // The wait for the simulator's reader is short by default, as long as asked otherwise.
  CHECK(parse({"fault", "clear", "all"}).timeout_s == 5.0);
  CHECK(parse({"fault", "clear", "all", "--timeout", "2s"}).timeout_s == 2.0);
  CHECK(parse({"--timeout", "3s", "fault", "sensor", "stuck", "1"}).timeout_s == 3.0);
  CHECK_THAT(faultText(parse({"fault", "sensor", "jump", "3", "5um"}).fault),
             Contains("channel 3") && Contains("5 um"));
}

TEST_CASE("fault: a bad word, channel or value exits 2 naming it", "[hexapodctl]") {
  CHECK_THAT(usageError({"fault"}), Contains("sensor") && Contains("clear"));
  CHECK_THAT(usageError({"fault", "motor", "dead", "1"}), Contains("'motor'"));
  CHECK_THAT(usageError({"fault", "sensor", "melted", "1"}),
             Contains("'melted'") && Contains("stuck"));
  CHECK_THAT(usageError({"fault", "actuator", "stuck", "1"}), Contains("'stuck'"));
  CHECK_THAT(usageError({"fault", "sensor", "stuck", "0"}), Contains("channel '0'"));
  CHECK_THAT(usageError({"fault", "sensor", "stuck", "7"}), Contains("channel '7'"));
  CHECK_THAT(usageError({"fault", "sensor", "stuck", "2.5"}), Contains("channel '2.5'"));
  CHECK_THAT(usageError({"fault", "sensor", "stuck"}), Contains("CH"));
  CHECK_THAT(usageError({"fault", "sensor", "stuck", "1", "5um"}), Contains("1 argument"));
  CHECK_THAT(usageError({"fault", "sensor", "jump", "1"}), Contains("LENGTH"));
  CHECK_THAT(usageError({"fault", "sensor", "jump", "1", "5"}),
             Contains("'5'") && Contains("missing unit"));
  CHECK_THAT(usageError({"fault", "sensor", "jump", "1", "5deg"}), Contains("'5deg'"));
  CHECK_THAT(usageError({"fault", "sensor", "noise", "1", "-1um"}), Contains("negative"));
  CHECK_THAT(usageError({"fault", "sensor", "drift", "1", "10um"}), Contains("'10um'"));
  CHECK_THAT(usageError({"fault", "actuator", "saturated", "1", "20mm"}), Contains("'20mm'"));
  CHECK_THAT(usageError({"fault", "actuator", "partial", "1", "1.5"}), Contains("gain '1.5'"));
  CHECK_THAT(usageError({"fault", "actuator", "partial", "1", "150%"}), Contains("gain '150%'"));
  CHECK_THAT(usageError({"fault", "clear"}), Contains("'all'"));
  CHECK_THAT(usageError({"fault", "clear", "every"}), Contains("channel 'every'"));
}

TEST_CASE("telescope play and compensation on|off", "[hexapodctl][telescope]") {
  auto o = parse({"telescope", "play", "slew.csv", "--rate", "10Hz", "--hold", "--domain", "3"});
  CHECK(o.verb == Verb::Telescope);
  CHECK(o.telescope_file == "slew.csv");
  CHECK(o.telescope_rate_hz == Approx(10));
  CHECK(o.telescope_hold);
  CHECK(o.domain == 3);
  o = parse({"telescope", "play", "slew.csv"});
  CHECK(o.telescope_rate_hz == Approx(20));  // the default
  CHECK_FALSE(o.telescope_hold);
  CHECK_FALSE(o.telescope_sim_clock);
  CHECK(parse({"telescope", "play", "--clock", "sim", "slew.csv"}).telescope_sim_clock);
  CHECK_THAT(usageError({"telescope", "play", "--clock", "gps", "slew.csv"}), Contains("--clock"));
  CHECK_THAT(usageError({"telescope"}), Contains("play"));
  CHECK_THAT(usageError({"telescope", "play"}), Contains("file"));
  CHECK_THAT(usageError({"telescope", "play", "f.csv", "--rate", "20"}), Contains("--rate"));
  CHECK_THAT(usageError({"telescope", "play", "f.csv", "--rate", "500Hz"}), Contains("--rate"));

  o = parse({"compensation", "on"});
  CHECK(o.verb == Verb::Compensation);
  CHECK(o.compensation_on);
  o = parse({"compensation", "off"});
  CHECK_FALSE(o.compensation_on);
  CHECK_THAT(usageError({"compensation"}), Contains("on or off"));
  CHECK_THAT(usageError({"compensation", "maybe"}), Contains("on or off"));
}
