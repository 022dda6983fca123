// What the planner's ACCEPTED ack promises (MotionPlan): the duration of the profile it
// starts, measured here by stepping until the motion ends, and the straight-line distance of
// the pivot and the rotation from the setpoint to the goal.
#include "test_planner_rig.hpp"

using namespace hexapod;
using namespace hexapod::test;

namespace {

/// Steps until the planner leaves `state`; returns the planner time of the step that left it.
double stepWhile(Rig& r, S state, double timeout) {
  for (const double end = r.t + timeout; r.t < end;) {
    const double t = r.t;
    r.step();
    if (r.planner.state() != state) return t;
  }
  FAIL("still " << toString(state) << " after " << timeout << " s");
  return 0;
}

const Ack& acceptedAck(const std::vector<Ack>& acks) {
  REQUIRE(!acks.empty());
  REQUIRE(acks.back().result == A::Accepted);
  return acks.back();
}

}  // namespace

TEST_CASE("planner: an accepted move reports its profile's duration and straight-line way",
          "[tcs][planner]") {
  Rig r;
  r.enable();
  const UserPose goal = user(10, -5, 3, 0, 0, 0.05);
  const auto m = r.move(goal);
  const double t0 = r.t;
  const MotionPlan plan = acceptedAck(r.send(m)).plan;
  CHECK(plan.distance == Approx(1e-3 * std::sqrt(100.0 + 25 + 9)).epsilon(1e-9));
  CHECK(plan.rotation == Approx(0.05 * kDeg).epsilon(1e-9));
  // The same profile the path math plans for this move and these limits ...
  const UserFrame frame(r.cfg.geometry.home, r.cfg.geometry.pivot);
  const auto expected = makeMove(r.cfg.geometry.home, frame.toBase(goal), r.cfg.geometry.pivot,
                                 r.cfg.initial_limits.motion);
  CHECK(plan.duration == Approx(expected->duration()).epsilon(1e-12));
  CHECK(plan.duration > 1.0);  // a 11.6 mm move at 10 mm/s
  // ... and the time the planner actually spends moving (one step of slack).
  const double end = stepWhile(r, S::Moving, 30);
  CHECK(end - t0 >= plan.duration - 1e-9);
  CHECK(end - t0 <= plan.duration + kDt + 1e-9);
  REQUIRE(r.runUntil([&] { return r.finalAck(m.id); }, 5));
  const Ack done = *r.last(m.id);
  CHECK(done.result == A::Completed);
  CHECK(done.plan.duration == 0);  // only ACCEPTED carries a plan
  CHECK(done.plan.distance == 0);
}

TEST_CASE("planner: a pure rotation about the pivot has no distance", "[tcs][planner]") {
  Rig r;
  r.enable();
  const MotionPlan plan = acceptedAck(r.send(r.move(user(0, 0, 0, 0.1, 0, 0)))).plan;
  CHECK(plan.distance < 1e-12);
  CHECK(plan.rotation == Approx(0.1 * kDeg).epsilon(1e-9));
  CHECK(plan.duration > 0);
}

TEST_CASE("planner: a blend and a stop report what is left from the setpoint", "[tcs][planner]") {
  Rig r;
  r.enable();
  REQUIRE(r.sendResult(r.move(user(40, 0, 0))) == A::Accepted);
  r.run(1.0);
  SECTION("blend to a new goal") {
    const Pose from = r.setpoints.back().sample.pose;
    const UserFrame frame(r.cfg.geometry.home, r.cfg.geometry.pivot);
    const Pose goal = frame.toBase(user(0, 20, 0));
    const auto b = r.move(user(0, 20, 0));
    const double t0 = r.t;
    const MotionPlan plan = acceptedAck(r.send(b)).plan;
    // From the setpoint of the last step (the blend starts one step later): within a step.
    const Eigen::Vector3d piv = r.cfg.geometry.pivot;
    CHECK(plan.distance ==
          Approx((goal.toBase(piv) - from.toBase(piv)).norm()).margin(0.011 * kDt));
    const double end = stepWhile(r, S::Moving, 30);
    CHECK(end - t0 >= plan.duration - 1e-9);
    CHECK(end - t0 <= plan.duration + kDt + 1e-9);
  }
  SECTION("stop") {
    const auto stop = r.cmd(CommandKind::Stop);
    const double t0 = r.t;
    const std::size_t from = r.setpoints.size() - 1;
    const MotionPlan plan = acceptedAck(r.send(stop)).plan;
    CHECK(plan.duration > 0);
    const double end = stepWhile(r, S::Stopping, 10);
    CHECK(end - t0 >= plan.duration - 1e-9);
    CHECK(end - t0 <= plan.duration + kDt + 1e-9);
    const Eigen::Vector3d piv = r.cfg.geometry.pivot;
    const double travelled =
        (r.setpoints.back().sample.pose.toBase(piv) - r.setpoints[from].sample.pose.toBase(piv))
            .norm();
    CHECK(plan.distance == Approx(travelled).margin(0.011 * kDt));  // 10 mm/s, one step
    CHECK(plan.rotation < 1e-12);
  }
}

TEST_CASE("planner: commands that do not move, and a track, plan nothing", "[tcs][planner]") {
  Rig r;
  r.step();
  const auto en = r.send(r.cmd(CommandKind::Enable));
  REQUIRE(en.back().result == A::Completed);
  CHECK(en.back().plan.duration == 0);
  r.step();
  Command tr = r.cmd(CommandKind::Track);
  tr.track_id = 7;
  const MotionPlan plan = acceptedAck(r.send(tr)).plan;
  CHECK(plan.duration == 0);  // open-ended
  CHECK(plan.distance == 0);
  CHECK(plan.rotation == 0);
}
