// The planner's lost-tracker rule (issue 13, network partition tracker / dome): in motion, a
// PlatformState older than lost_tracker_age for kLostTrackerConfirm of steps is a FAULT that
// stops the plan and lets go (enable false), so the plan does not run on while the tracker
// holds, and a healed link brings a disable instead of a setpoint far ahead.
#include "test_planner_rig.hpp"

using namespace hexapod;
using namespace hexapod::test;

namespace {

// Enabled and moving 30 mm along x, 0.3 s into the move (cruising).
std::uint64_t startMoving(Rig& r) {
  r.estimate_age = 0.5e-3;
  r.enable();
  const auto m = r.move(user(30, 0, 0));
  REQUIRE(r.sendResult(m) == A::Accepted);
  r.run(0.3);
  REQUIRE(r.planner.state() == S::Moving);
  return m.id;
}

// Steps while the newest PlatformState ages on (none arrives): the age grows with the clock.
void ageFor(Rig& r, double from_age, double seconds) {
  for (double a = from_age; a < from_age + seconds - 1e-12; a += kDt) {
    r.estimate_age = a;
    r.step();
  }
}

}  // namespace

TEST_CASE("planner: in motion a lost tracker is a FAULT within lost_tracker_age + confirm",
          "[tcs][planner]") {
  Rig r;
  const auto id = startMoving(r);
  const double t_last = r.t;  // the last PlatformState arrived here
  // Up to lost_tracker_age: still moving (a late sample is no lost tracker).
  ageFor(r, 0, r.cfg.lost_tracker_age);
  CHECK(r.planner.state() == S::Moving);
  REQUIRE(r.runUntil(
      [&] {
        r.estimate_age = r.t - t_last;
        return r.planner.state() == S::Fault;
      },
      0.1));
  const double detect = r.t - t_last;
  CHECK(detect <= r.cfg.lost_tracker_age + kLostTrackerConfirm + 3 * kDt);
  CHECK(detect >= r.cfg.lost_tracker_age + kLostTrackerConfirm - kDt);
  // The plan stopped and let go: enable false, no motion owed, the move FAILED with why.
  CHECK_FALSE(r.setpoints.back().enable);
  CHECK_FALSE(r.setpoints.back().in_motion);
  REQUIRE(r.last(id));
  CHECK(r.last(id)->result == A::Failed);
  CHECK(contains(r.last(id)->reason, "lost the tracker"));
  REQUIRE_FALSE(r.events.empty());
  CHECK(r.events.back().to == S::Fault);
  CHECK(contains(r.events.back().text, "lost the tracker"));
  // While in FAULT the setpoint follows the estimate (no jump at the next ENABLE).
  const Pose held = *r.estimate;
  r.run(0.05);
  CHECK((r.setpoints.back().sample.pose.position - held.position).norm() < 1e-12);
  // Healed: fresh samples again; CLEAR_FAULT and ENABLE start where the platform is.
  r.estimate_age = 0.5e-3;
  r.step();
  REQUIRE(r.sendResult(r.cmd(CommandKind::ClearFault)) == A::Completed);
  REQUIRE(r.sendResult(r.cmd(CommandKind::Enable)) == A::Completed);
  r.step();
  CHECK(r.setpoints.back().enable);
  CHECK((r.setpoints.back().sample.pose.position - held.position).norm() < 1e-9);
  r.moveTo(user(0, 0, 0));
}

TEST_CASE("planner: the lost-tracker rule ignores one stale step, rest and lockstep",
          "[tcs][planner]") {
  SECTION("a stall of the planner itself: one or a few stale steps, then fresh") {
    Rig r;
    startMoving(r);
    // kLostTrackerConfirm minus one step of ages far over the limit (the loop ran first after
    // a stall, before the reader took the queued samples), then a fresh one.
    ageFor(r, 0.2, kLostTrackerConfirm - kDt);
    r.estimate_age = 0.5e-3;
    r.run(0.01);
    CHECK(r.planner.state() == S::Moving);
    ageFor(r, 0.2, kLostTrackerConfirm - kDt);
    r.estimate_age = 0.5e-3;
    r.run(0.01);
    CHECK(r.planner.state() == S::Moving);
  }
  SECTION("at rest a stale PlatformState is judged by estimate_timeout, not this rule") {
    Rig r;
    r.estimate_age = 0.5e-3;
    r.enable();
    ageFor(r, 0, 0.08);  // older than lost_tracker_age, the estimate still present
    CHECK(r.planner.state() == S::EnabledIdle);
  }
  SECTION("lockstep (no age): the rule is off") {
    Rig r;
    startMoving(r);
    r.estimate_age.reset();
    r.run(0.1);
    CHECK(r.planner.state() == S::Moving);
  }
  SECTION("an age that is not a number counts as lost") {
    Rig r;
    startMoving(r);
    r.estimate_age = std::nan("");
    r.run(0.02);
    CHECK(r.planner.state() == S::Fault);
  }
  SECTION("the configuration names the field") {
    PlannerConfig c = rigConfig();
    c.lost_tracker_age = 0;
    try {
      Planner p(c);
      FAIL("accepted lost_tracker_age 0");
    } catch (const std::invalid_argument& e) {
      CHECK(contains(e.what(), "lost_tracker_age"));
    }
  }
}
