// Planner moves: completion in position, settle timeout, stop, blend, disable during a move,
// and the controller fault that predates an enable. (The state table and the command checks
// are test_planner.cpp, tracking test_planner_track.cpp.)
#include "test_planner_rig.hpp"

using namespace hexapod;
using namespace hexapod::test;

TEST_CASE("planner: a move completes in position at its goal", "[tcs][planner]") {
  Rig r;
  r.enable();
  const UserPose goal = user(10, -5, 3, 0.1, 0, -0.05);
  const auto id = r.moveTo(goal);
  const Status s = r.planner.status();
  CHECK(s.state == S::EnabledIdle);
  CHECK(s.in_position);
  CHECK((s.estimated.translation - goal.translation).norm() < 1e-9);
  CHECK((s.estimated.rotation - goal.rotation).norm() < 1e-9);
  CHECK(r.last(id)->result == A::Completed);
  // Relative: by the offset from the current target.
  const auto rel = r.move(user(1, 1, 0), CommandKind::MoveRelative);
  REQUIRE(r.sendResult(rel) == A::Accepted);
  REQUIRE(r.runUntil([&] { return r.finalAck(rel.id); }, 30));
  CHECK(r.planner.status().target.translation.x() == Approx(0.011).margin(1e-12));
  CHECK(r.planner.status().target.translation.y() == Approx(-0.004).margin(1e-12));
}

TEST_CASE("planner: a move that does not come in position fails after settle_timeout",
          "[tcs][planner]") {
  PlannerConfig c = rigConfig();
  c.settle_timeout = 0.5;
  Rig r(c);
  r.enable();
  const auto m = r.move(user(2, 0, 0));
  REQUIRE(r.sendResult(m) == A::Accepted);
  const Pose stuck = r.cfg.geometry.home;  // the platform does not follow
  for (int i = 0; i < 5000 && !r.finalAck(m.id); ++i) {
    r.step();
    r.estimate = stuck;
  }
  REQUIRE(r.last(m.id));
  CHECK(r.last(m.id)->result == A::Failed);
  CHECK(contains(r.last(m.id)->reason, "not in position"));
}

TEST_CASE("planner: stop mid-move ends at rest on the straight line", "[tcs][planner]") {
  Rig r;
  r.enable();
  const Pose start = r.cfg.geometry.home;
  const UserPose goal_u = user(40, -20, 10, 0.3, -0.2, 0.1);
  const auto m = r.move(goal_u);
  REQUIRE(r.sendResult(m) == A::Accepted);
  r.run(1.5);
  const auto stop = r.cmd(CommandKind::Stop);
  REQUIRE(r.sendResult(stop) == A::Accepted);
  CHECK(r.last(m.id)->result == A::Failed);
  CHECK(contains(r.last(m.id)->reason, "stopped"));
  const std::size_t from = r.setpoints.size();
  REQUIRE(r.runUntil([&] { return r.finalAck(stop.id); }, 10));
  CHECK(r.last(stop.id)->result == A::Completed);
  CHECK(r.planner.state() == S::EnabledIdle);
  const Pose goal = UserFrame(start, r.cfg.geometry.pivot).toBase(goal_u);
  const Eigen::Vector3d piv = r.cfg.geometry.pivot, c0 = start.toBase(piv),
                        dir = (goal.toBase(piv) - c0).normalized();
  const Eigen::AngleAxisd full(goal.rotation * start.rotation.conjugate());
  double off_line = 0, off_axis = 0;
  for (std::size_t i = from; i < r.setpoints.size(); ++i) {
    const Pose& p = r.setpoints[i].sample.pose;
    const Eigen::Vector3d d = p.toBase(piv) - c0;
    off_line = std::max(off_line, (d - d.dot(dir) * dir).norm());
    const Eigen::AngleAxisd aa(p.rotation * start.rotation.conjugate());
    if (aa.angle() > 1e-9)
      off_axis = std::max(off_axis, aa.axis().cross(full.axis()).norm() * aa.angle());
  }
  CHECK(off_line < 1e-9);
  CHECK(off_axis < 1e-9);
  const SetpointOut end = r.setpoints.back();
  CHECK(end.sample.velocity.norm() < 1e-12);
  CHECK_FALSE(end.in_motion);
  r.run(0.1);
  CHECK((r.setpoints.back().sample.pose.position - end.sample.pose.position).norm() < 1e-12);
}

namespace {
/// Largest step-to-step change of the setpoint's pivot velocity (m/s) over `sp`.
double maxVelocityJump(const std::vector<SetpointOut>& sp, const Eigen::Vector3d& pivot) {
  double worst = 0;
  for (std::size_t i = 2; i < sp.size(); ++i) {
    const Eigen::Vector3d a = sp[i - 2].sample.pose.toBase(pivot),
                          b = sp[i - 1].sample.pose.toBase(pivot),
                          c = sp[i].sample.pose.toBase(pivot);
    worst = std::max(worst, ((c - b) - (b - a)).norm() / kDt);
  }
  return worst;
}
}  // namespace

TEST_CASE("planner: a new move during a move blends without a jump, or is rejected",
          "[tcs][planner]") {
  SECTION("blend") {
    Rig r;
    r.enable();
    const auto a = r.move(user(30, 0, 0));
    REQUIRE(r.sendResult(a) == A::Accepted);
    r.run(1.2);
    const auto b = r.move(user(0, 20, 5, 0, 0.2));
    REQUIRE(r.sendResult(b) == A::Accepted);
    CHECK(r.last(a.id)->result == A::Failed);
    CHECK(contains(r.last(a.id)->reason, "superseded"));
    REQUIRE(r.runUntil([&] { return r.finalAck(b.id); }, 30));
    CHECK(r.last(b.id)->result == A::Completed);
    // Acceleration limit 0.02 m/s^2: the velocity changes by at most a dt per step.
    const double lim = r.cfg.initial_limits.motion.translation.acceleration;
    CHECK(maxVelocityJump(r.setpoints, r.cfg.geometry.pivot) / kDt < lim * 1.05);
    CHECK((r.planner.status().estimated.translation - user(0, 20, 5).translation).norm() < 1e-9);
  }
  SECTION("reject") {
    PlannerConfig c = rigConfig();
    c.on_new_move = OnNewMove::Reject;
    Rig r(c);
    r.enable();
    const auto a = r.move(user(30, 0, 0));
    REQUIRE(r.sendResult(a) == A::Accepted);
    r.run(0.5);
    const auto acks = r.send(r.move(user(0, 20, 0)));
    CHECK(acks.at(0).result == A::Rejected);
    CHECK(contains(acks.at(0).reason, "busy"));
    REQUIRE(r.runUntil([&] { return r.finalAck(a.id); }, 30));
    CHECK(r.last(a.id)->result == A::Completed);
  }
}

TEST_CASE("planner: disable during a move stops under control first", "[tcs][planner]") {
  Rig r;
  r.enable();
  const auto m = r.move(user(30, 0, 0));
  REQUIRE(r.sendResult(m) == A::Accepted);
  r.run(1.0);
  const auto d = r.cmd(CommandKind::Disable);
  REQUIRE(r.sendResult(d) == A::Accepted);
  CHECK(r.planner.state() == S::Stopping);
  REQUIRE(r.runUntil([&] { return r.finalAck(d.id); }, 10));
  CHECK(r.last(d.id)->result == A::Completed);
  CHECK(r.planner.state() == S::Disabled);
  CHECK(r.last(m.id)->result == A::Failed);
  CHECK(maxVelocityJump(r.setpoints, r.cfg.geometry.pivot) / kDt < 0.02 * 1.05);
}

TEST_CASE("planner: a controller FAULT reported before the enable does not fault the new enable",
          "[tcs][planner]") {
  Rig r;
  r.step();
  const double before_enable = r.t;
  r.run(0.1);
  r.enable();
  // The controller's last Health still says FAULT (its ENABLED report is late): no fault.
  r.controller_fault = true;
  r.controller_report_time = before_enable;
  r.run(0.5);  // ten times the 50 ms grace
  CHECK(r.planner.state() == S::EnabledIdle);
  // A FAULT reported after the enable is one.
  r.controller_report_time = r.t;
  r.run(0.1);
  CHECK(r.planner.state() == S::Fault);
  // A report without a time (e.g. no Health at all) is current.
  Rig q;
  q.enable();
  q.controller_fault = true;
  q.run(0.1);
  CHECK(q.planner.state() == S::Fault);
}
