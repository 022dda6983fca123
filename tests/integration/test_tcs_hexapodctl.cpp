// The TCS interface end to end: the whole system in lockstep simulation on a private domain,
// driven by hexapodctl processes as an engineer or a script would. Every refusal must come
// before anything moves: the estimated pose is compared before and after.
#include "tcs_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <thread>

namespace hexapod {

using Catch::Matchers::Contains;
using test::hexapodctl;
using test::hexapodctlEnabled;
using test::jsonField;
using test::jsonIndex;

namespace {

constexpr int kDomain = 190;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string statusJson() {
  const auto r = hexapodctl(kDomain, "status --json");
  INFO(r.out);
  REQUIRE(r.code == 0);
  return r.out;
}

// The estimated pose now, and again after `settle`: a refused command must not have moved it.
void requireUnmoved(test::System& sys, const msg::PlatformState& before) {
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto after = sys.monitor->state();
  REQUIRE(after);
  CHECK(test::translationDistance(before, *after) < 1e-6);
  CHECK(test::rotationDistance(before, *after) < 1e-6);
}

}  // namespace

TEST_CASE("hexapodctl round trip: status, enable, moves, refusals, stop, home",
          "[integration][tcs]") {
  test::System sys(kDomain, dds::ClockMode::Lockstep, "tcs-hexapodctl");
  sys.start();
  REQUIRE(sys.ready());

  // A late joiner (every hexapodctl process is one) gets the status at once.
  {
    const auto js = statusJson();
    CHECK(jsonField(js, "state") == "DISABLED");
  }

  // Wrong state: a move while disabled is rejected; nothing moves.
  {
    const auto before = sys.monitor->state();
    REQUIRE(before);
    const auto r = hexapodctl(kDomain, "move x=1mm");
    INFO(r.out);
    CHECK(r.code == 1);
    CHECK_THAT(r.out, Contains("REJECTED"));
    CHECK_THAT(lower(r.out), Contains("enable") || Contains("disabled"));
    requireUnmoved(sys, *before);
  }

  {
    const auto r = hexapodctl(kDomain, "enable --timeout 10s");
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Contains("completed"));
  }

  // Relative, then absolute; the status reports in position at the target (user frame, SI).
  {
    const auto r = hexapodctlEnabled(kDomain, "move --relative x=5mm rz=0.02deg");
    INFO(r.out);
    REQUIRE(r.code == 0);
    // The ACCEPTED line says what was planned: duration, the pivot's way, the rotation.
    CHECK_THAT(r.out, Contains("accepted: ") && Contains(" s, 5.000 mm, 0.0200 deg"));
    CHECK(r.out.find('\r') == std::string::npos);  // a pipe gets whole lines
    const auto js = statusJson();
    INFO(js);
    CHECK(jsonField(js, "state") == "ENABLED_IDLE");
    CHECK(jsonField(js, "in_position") == "true");
    const auto target = jsonField(jsonField(js, "target"), "translation_m");
    CHECK(jsonIndex(target, 0) == Approx(0.005).margin(1e-5));  // from where ENABLE found it
    const auto est = jsonField(jsonField(js, "estimated"), "translation_m");
    CHECK(jsonIndex(est, 0) == Approx(0.005).margin(2e-6));
    const auto rot = jsonField(jsonField(js, "estimated"), "rotation_rad");
    CHECK(jsonIndex(rot, 2) == Approx(0.02 * M_PI / 180).margin(2e-6));
  }
  {
    const auto r = hexapodctlEnabled(kDomain, "move x=2mm y=-3mm z=1mm rx=0.01deg");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const auto js = statusJson();
    INFO(js);
    CHECK(jsonField(js, "in_position") == "true");
    const auto t = jsonField(jsonField(js, "estimated"), "translation_m");
    CHECK(jsonIndex(t, 0) == Approx(0.002).margin(2e-6));
    CHECK(jsonIndex(t, 1) == Approx(-0.003).margin(2e-6));
    CHECK(jsonIndex(t, 2) == Approx(0.001).margin(2e-6));
    const auto rz = jsonField(jsonField(js, "target"), "rotation_rad");
    CHECK(jsonIndex(rz, 2) == Approx(0.0).margin(1e-12));  // absolute: axes not given are 0
  }

  // Out of the workspace: rejected with a reason naming the limit, exit 1, nothing moved.
  for (const char* move : {"move x=500mm", "move rx=30deg", "move --relative z=-400mm"}) {
    const auto before = sys.monitor->state();
    REQUIRE(before);
    const auto r = hexapodctlEnabled(kDomain, move);
    INFO(move << ": " << r.out);
    CHECK(r.code == 1);
    CHECK_THAT(r.out, Contains("REJECTED"));
    CHECK_THAT(lower(r.out), Contains("workspace") || Contains("limit") || Contains("stroke"));
    requireUnmoved(sys, *before);
  }

  // Too late: a command whose deadline passed before it arrived is rejected, nothing moves.
  {
    const auto before = sys.monitor->state();
    REQUIRE(before);
    const auto r = hexapodctlEnabled(kDomain, "move --relative x=1mm --valid-for 0");
    INFO(r.out);
    CHECK(r.code == 1);
    CHECK_THAT(lower(r.out), Contains("late") || Contains("expired") || Contains("deadline") ||
                                 Contains("valid"));
    requireUnmoved(sys, *before);
  }

  // Usage errors are caught before anything is sent.
  {
    const auto r = hexapodctl(kDomain, "move x=10");
    CHECK(r.code == 2);  // usage
    CHECK_THAT(r.out, Contains("'x=10'") && Contains("missing unit"));
  }

  // Stop mid-move: the move fails (stopped), the platform ends at rest short of the goal.
  {
    const auto r = hexapodctlEnabled(kDomain, "move x=90mm --no-wait");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const auto s = hexapodctlEnabled(kDomain, "stop --timeout 20s");
    INFO(s.out);
    CHECK(s.code == 0);
    REQUIRE(dds::Monitor::waitUntil(
        [&] {
          const auto sp = sys.monitor->setpoint();
          return sp && !sp->in_motion();
        },
        std::chrono::seconds(30)));
    const auto js = statusJson();
    INFO(js);
    CHECK(jsonField(js, "state") == "ENABLED_IDLE");
    const double x = jsonIndex(jsonField(jsonField(js, "commanded"), "translation_m"), 0);
    CHECK(x > 0.002);
    CHECK(x < 0.089);
  }

  // Pivot and limits: accepted while idle and reported by the status; over the hard limit
  // rejected.
  {
    auto r = hexapodctlEnabled(kDomain, "limits vel=5mm/s");
    INFO(r.out);
    CHECK(r.code == 0);
    auto js = statusJson();
    CHECK(std::stod(jsonField(jsonField(js, "limits"), "translation_velocity_mps")) ==
          Approx(0.005));
    r = hexapodctlEnabled(kDomain, "limits vel=10m/s");
    INFO(r.out);
    CHECK(r.code == 1);
    CHECK_THAT(lower(r.out), Contains("limit") || Contains("velocity"));
    r = hexapodctlEnabled(kDomain, "pivot 0 0 400mm");
    INFO(r.out);
    CHECK(r.code == 0);
    js = statusJson();
    CHECK(jsonIndex(jsonField(js, "pivot_m"), 2) == Approx(0.4));
  }

  {
    const auto r = hexapodctlEnabled(kDomain, "home");
    INFO(r.out);
    CHECK(r.code == 0);
    const auto js = statusJson();
    INFO(js);
    CHECK(jsonField(js, "in_position") == "true");
    CHECK(jsonIndex(jsonField(jsonField(js, "estimated"), "translation_m"), 0) ==
          Approx(0).margin(2e-6));
  }

  // Abort: safe state at once (the controller brakes).
  {
    const auto r = hexapodctl(kDomain, "abort");
    INFO(r.out);
    CHECK(r.code == 0);
    CHECK(dds::Monitor::waitUntil(
        [&] {
          const auto c = sys.monitor->command();
          return c && c->mode() == msg::ACTUATOR_BRAKE;
        },
        std::chrono::seconds(5)));
  }
}

TEST_CASE("hexapodctl without a planner times out with exit code 3", "[integration][tcs]") {
  const auto r = hexapodctl(199, "enable --timeout 1s");
  INFO(r.out);
  CHECK(r.code == 3);
  CHECK_THAT(r.out, Contains("domain 199"));
  const auto s = hexapodctl(199, "status --timeout 1s");
  CHECK(s.code == 3);
}

TEST_CASE("late joiner gets the durable HexapodStatus published before it joined",
          "[integration][tcs]") {
  test::System sys(191, dds::ClockMode::Lockstep, "tcs-late-joiner");
  // The planner's own config, but status every 5 s: a sample seen within 2 s of joining that
  // was published before the join can only come from the durable (transient-local) history.
  sys.overrideConfig("trajectory_planner", "status_rate_hz", "0.2");
  sys.start();
  REQUIRE(sys.ready());
  dds::Node late(dds::NodeOptions{191, sys.options.deploy_dir + "/qos/single_host.xml",
                                  "hexapod.participant", "late-joiner", 0});
  const std::uint64_t created = dds::wallNs();
  test::StatusWatch w(late);
  REQUIRE(dds::Monitor::waitUntil([&] { return w.latest().has_value(); }, std::chrono::seconds(2)));
  std::lock_guard<std::mutex> l(w.m);
  CHECK(w.seen.front().header().publish_time_ns() < created);
}

}  // namespace hexapod
