// hexapodctl's motion feedback: the plan of an ACCEPTED ack, the progress line (way to go, pose
// error), how it goes to a terminal or a pipe, and the times of watched events.
#include "print.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod;
using namespace hexapod::ctl;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kArcsec = kDeg / 3600;
// 2026-12-19T18:40:01.123456789Z
constexpr std::uint64_t kWall = 1797705601123456789ull;

msg::CommandAck accepted(double duration_s, double distance_m, double rotation_rad) {
  msg::CommandAck a;
  a.result(msg::ACK_ACCEPTED);
  a.planned_duration_s(duration_s);
  a.planned_distance_m(distance_m);
  a.planned_rotation_rad(rotation_rad);
  return a;
}

// Moving along x to 10 mm: the setpoint at 4 mm, the estimate 1.2 um behind it and rotated
// 1 arcsec about z from it.
msg::HexapodStatus moving() {
  msg::HexapodStatus s;
  s.state(msg::HEXAPOD_MOVING);
  s.target().translation_m({0.010, 0, 0});
  s.target().rotation_rad({0, 0, 0.1 * kDeg});
  s.commanded().translation_m({0.004, 0, 0});
  s.estimated().translation_m({0.004 - 1.2e-6, 0, 0});
  s.estimate_valid(true);
  s.commanded_base().quaternion({1, 0, 0, 0});
  const double h = 0.5 * kArcsec;
  s.estimated_base().quaternion({std::cos(h), 0, 0, std::sin(h)});
  return s;
}

}  // namespace

TEST_CASE("times are ISO 8601 UTC with milliseconds", "[hexapodctl]") {
  CHECK(isoUtc(0) == "1970-01-01T00:00:00.000Z");
  CHECK(isoUtc(kWall) == "2026-12-19T18:40:01.123Z");
  CHECK(isoUtc(951782400999000000ull) == "2000-02-29T00:00:00.999Z");  // leap day, ms truncated
}

TEST_CASE("an accepted move prints its planned duration and way", "[hexapodctl]") {
  CHECK(formatPlan(accepted(12.4, 0.010, 0)) == "12.4 s, 10.000 mm, 0.0000 deg");
  CHECK(formatPlan(accepted(0.36, 0, 0.1 * kDeg)) == "0.4 s, 0.000 mm, 0.1000 deg");
  CHECK(formatPlan(accepted(0, 0, 0)) == "open-ended");  // a track stream
}

TEST_CASE("the progress line: elapsed, remaining, way to go, pose error", "[hexapodctl]") {
  const auto a = accepted(12.4, 0.010, 0);
  const auto s = moving();
  const std::string line = formatProgress(7.4, a, &s);
  INFO(line);
  CHECK_THAT(line, StartsWith("MOVING"));
  CHECK_THAT(line, Contains("7.4 s,   5.0 s left"));
  CHECK_THAT(line, Contains("to go    6.000 mm  0.1000 deg"));
  CHECK_THAT(line, Contains("error    1.20 um   1.00 arcsec"));
  // Past the planned end (settling): nothing left, never negative.
  CHECK_THAT(formatProgress(13.0, a, &s), Contains("0.0 s left"));
  CHECK_THAT(formatProgress(0.2, accepted(0, 0, 0), &s), Contains("(open-ended)"));
  CHECK_THAT(formatProgress(0.2, a, nullptr), Contains("no status yet"));
  auto invalid = s;
  invalid.estimate_valid(false);
  CHECK_THAT(formatProgress(1, a, &invalid), Contains("no valid estimate"));
  // In position: zeros, not -0.000 from nm-level noise.
  auto there = s;
  there.commanded() = there.target();
  there.estimated() = there.target();
  there.commanded_base().quaternion({1, 0, 0, 0});
  there.estimated_base().quaternion({-1, 0, 0, 1e-12});  // the same orientation
  const std::string done = formatProgress(12.5, a, &there);
  INFO(done);
  CHECK_THAT(done, Contains("to go    0.000 mm  0.0000 deg"));
  CHECK_THAT(done, Contains("error    0.00 um   0.00 arcsec"));
}

TEST_CASE("progress on a terminal rewrites one line, on a pipe prints timed lines",
          "[hexapodctl]") {
  SECTION("terminal") {
    ProgressLine p(true);
    CHECK(p.finish().empty());  // nothing shown, nothing to end
    CHECK(p.update("a", 0.0, kWall) == "\ra\x1b[K");
    CHECK(p.update("b", 0.1, kWall) == "\rb\x1b[K");  // every update, no newline
    CHECK(p.finish() == "\n");
    CHECK(p.finish().empty());
  }
  SECTION("pipe") {
    ProgressLine p(false);
    CHECK(p.update("a", 10.0, kWall) == "2026-12-19T18:40:01.123Z a\n");
    CHECK(p.update("b", 10.5, kWall).empty());  // at most one line a second
    CHECK(p.update("c", 10.99, kWall).empty());
    const std::string next = p.update("d", 11.0, kWall + 1000000000ull);
    CHECK(next == "2026-12-19T18:40:02.123Z d\n");
    CHECK(next.find('\r') == std::string::npos);
    CHECK(p.finish().empty());  // the lines are complete already
  }
}

TEST_CASE("watched events carry their time; replayed ones are marked", "[hexapodctl]") {
  msg::HexapodEvent e;
  e.time_ns(kWall);
  e.from_state(msg::HEXAPOD_ENABLED_IDLE);
  e.to_state(msg::HEXAPOD_MOVING);
  e.command_id(42);
  e.text("move 42 (1.234 s)");
  CHECK(formatEvent(e, kWall) ==
        "2026-12-19T18:40:01.123Z event: ENABLED_IDLE -> MOVING (command 42): move 42 (1.234 s)");
  CHECK_THAT(formatEvent(e, kWall + 1), StartsWith("2026-12-19T18:40:01.123Z event (before this "
                                                   "watch): ENABLED_IDLE -> MOVING"));
  CHECK_THAT(formatEvent(e, kWall + 1), EndsWith(": move 42 (1.234 s)"));
}
