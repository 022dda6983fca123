// trajectory_planner's control period (tcs::PlannerCycle: the planner's step and the sensor
// lengths and rates of the setpoint) allocates nothing in any steady state: idle, in the
// middle of a move, during a controlled stop, tracking between samples, in FAULT. Transitions
// (a command, its acks and events, a fault's text) may allocate and are outside the counts;
// each count follows a warm-up. The counter is tests/unit/support/allocation_counter.cpp.
#include "../support/allocation_counter.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/tcs/planner_cycle.hpp"
#include "test_planner_rig.hpp"

using namespace hexapod;
using namespace hexapod::test;

namespace {

/// PlannerCycle against an ideal platform (the estimate is the previous setpoint), 1 kHz.
struct CycleRig {
  PlannerConfig cfg = rigConfig();
  PlannerCycle cycle{cfg};
  double t = 0;
  Pose estimate = cfg.geometry.home;
  bool estimate_valid = true;
  std::uint64_t next_id = 1;

  void step() {
    PlannerInputs in;
    in.time = t;
    if (estimate_valid) in.estimate = estimate;
    const CycleOutput& out = cycle.step(in);
    estimate = out.setpoint.sample.pose;
    t += kDt;
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) step();
  }
  /// Outside the counts: the command and what it produces.
  AckResult send(CommandKind k, const UserPose& target = {}) {
    Command c;
    c.id = next_id++;
    c.sender = "test";
    c.kind = k;
    c.target = target;
    c.track_id = 5;
    PlannerInputs in;
    in.time = t;
    in.estimate = estimate;
    cycle.beforeCommands(in);
    cycle.planner().command(c, t);
    const auto acks = cycle.planner().takeAcks();
    cycle.planner().takeEvents();
    REQUIRE(!acks.empty());
    return acks.back().result;
  }
  void drain() {
    cycle.planner().takeAcks();
    cycle.planner().takeEvents();
  }
};

}  // namespace

TEST_CASE("planner cycle: setpoint with the sensor lengths and rates of its pose",
          "[tcs][planner]") {
  CycleRig r;
  r.steps(2);
  REQUIRE(r.send(CommandKind::Enable) == A::Completed);
  REQUIRE(r.send(CommandKind::MoveAbsolute, user(20, 0, 0)) == A::Accepted);
  r.steps(500);
  PlannerInputs in;
  in.time = r.t;
  in.estimate = r.estimate;
  const CycleOutput out = r.cycle.step(in);
  const auto& legs = r.cfg.geometry.sensors.legs;
  const Pose& p = out.setpoint.sample.pose;
  CHECK((out.sensor_lengths - legLengths(legs, p)).norm() < 1e-12);
  // The rates are the lengths' time derivative along the path (central difference).
  const double h = 1e-4;
  const Vector6d v = out.setpoint.sample.velocity;
  REQUIRE(v.norm() > 1e-3);
  auto shifted = [&](double s) {
    Pose q = p;
    q.position += s * v.head<3>();
    const Eigen::Vector3d w = s * v.tail<3>();
    if (w.norm() > 0)
      q.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * q.rotation;
    return legLengths(legs, q);
  };
  const Vector6d numeric = (shifted(h) - shifted(-h)) / (2 * h);
  CHECK((out.sensor_velocity - numeric).norm() < 1e-9);
}

TEST_CASE("planner cycle: no allocation in any steady state", "[tcs][planner][realtime]") {
  CycleRig r;
  r.steps(10);
  REQUIRE(r.send(CommandKind::Enable) == A::Completed);
  r.steps(10);
  CHECK(allocationsDuring([&] { r.steps(1000); }) == 0);  // idle, holding

  // A command allocates (its acks, its event's text): the counter is live.
  CHECK(allocationsDuring([&] {
          REQUIRE(r.send(CommandKind::MoveAbsolute, user(40, -20, 10, 0.3, 0, 0.1)) == A::Accepted);
        }) > 0);
  r.steps(100);
  r.drain();
  CHECK(allocationsDuring([&] { r.steps(1000); }) == 0);  // mid-move (the move takes > 4 s)
  REQUIRE(r.cycle.planner().state() == S::Moving);

  REQUIRE(r.send(CommandKind::Stop) == A::Accepted);
  r.steps(10);
  CHECK(allocationsDuring([&] { r.steps(100); }) == 0);  // decelerating
  REQUIRE(r.cycle.planner().state() == S::Stopping);
  r.steps(3000);
  r.drain();
  REQUIRE(r.cycle.planner().state() == S::EnabledIdle);

  // Tracking: samples arrive between periods (outside the count); the periods between them
  // interpolate.
  REQUIRE(r.send(CommandKind::Track) == A::Accepted);
  std::uint64_t seq = 0;
  auto feed = [&] {
    TrackSample s;
    s.track_id = 5;
    s.seq = ++seq;
    s.time = r.t + 0.2;
    s.pose = user(1e-3 * static_cast<double>(seq), 0, 0);
    REQUIRE(r.cycle.planner().track(s, r.t).empty());
  };
  for (int k = 0; k < 40; ++k) {  // 2 s at 20 Hz: capture and follow
    feed();
    r.steps(50);
  }
  r.drain();
  REQUIRE(r.cycle.planner().state() == S::Tracking);
  long made = 0;
  for (int k = 0; k < 20; ++k) {
    feed();
    made += allocationsDuring([&] { r.steps(50); });
  }
  CHECK(made == 0);
  r.drain();

  // FAULT: the estimate lost (the fault's text allocates once), then held there.
  r.estimate_valid = false;
  r.steps(500);
  r.drain();
  REQUIRE(r.cycle.planner().state() == S::Fault);
  CHECK(allocationsDuring([&] { r.steps(1000); }) == 0);
}
