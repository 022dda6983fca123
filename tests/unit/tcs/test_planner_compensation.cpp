// The look-up compensation inside tcs::Planner (issue 17): every setpoint is the demand plus
// the compensation (user frame); holds, moves and in-position are of the demand; frozen while
// exposing; a switch moves nothing until the next move command.
#include "test_planner_rig.hpp"

using namespace hexapod;
using namespace hexapod::test;

namespace {

PlannerConfig compensatedConfig() {
  PlannerConfig c = rigConfig();
  CompensationParams p;
  p.axes[1].elevation = {40e-6, -30e-6, 0, 0, 0};  // y (m)
  p.axes[3].elevation = {20e-6, -12e-6, 0, 0, 0};  // rx (rad)
  p.catch_up_time = 1.0;
  c.compensation = p;
  return c;
}

double modelY(double e) { return 40e-6 - 30e-6 * e; }

UserPose sent(const Rig& r, const SetpointOut& o) {
  return UserFrame(r.cfg.geometry.home, r.cfg.geometry.pivot).fromBase(o.sample.pose);
}

}  // namespace

TEST_CASE("planner compensation: setpoints carry it, moves and in-position are of the demand",
          "[tcs][precision]") {
  Rig r(compensatedConfig());
  r.telescope = TelescopeInput{M_PI / 2, 293.15, false};
  r.enable();
  // Enabling does not move the platform: the demand is where it is less the compensation.
  CHECK((r.setpoints.back().sample.pose.position - r.cfg.geometry.home.position).norm() < 1e-12);
  Status st = r.planner.status();
  CHECK(st.compensation_configured);
  CHECK(st.compensation_enabled);
  CHECK(st.compensation(1) == Approx(modelY(M_PI / 2)));
  CHECK(st.commanded.translation.y() == Approx(-modelY(M_PI / 2)).margin(1e-12));

  const std::uint64_t id = r.moveTo(user(1, 0, 0));
  CHECK(r.last(id)->result == AckResult::Completed);
  UserPose u = sent(r, r.setpoints.back());
  CHECK(u.translation.x() == Approx(1e-3).margin(1e-12));
  CHECK(u.translation.y() == Approx(modelY(M_PI / 2)).margin(1e-12));
  CHECK(u.rotation.x() == Approx(20e-6 - 12e-6 * M_PI / 2).margin(1e-12));
  CHECK(r.planner.status().in_position);

  // The telescope slews: the setpoint follows the model while idle...
  for (int k = 0; k < 2000; ++k) {
    r.telescope->elevation = M_PI / 2 - 0.05 * k * kDt;
    r.step();
  }
  u = sent(r, r.setpoints.back());
  CHECK(u.translation.y() == Approx(modelY(r.telescope->elevation)).margin(1e-10));
  // ...and not at all while exposing.
  r.telescope->exposing = true;
  r.step();
  const Pose held = r.setpoints.back().sample.pose;
  int changes = 0;
  for (int k = 0; k < 2000; ++k) {
    r.telescope->elevation -= 0.05 * kDt;
    r.step();
    if (!(r.setpoints.back().sample.pose.position == held.position)) ++changes;
    CHECK(r.planner.status().compensation_frozen);
  }
  CHECK(changes == 0);
  // After it, caught up without a step.
  r.telescope->exposing = false;
  double max_step = 0;
  Eigen::Vector3d prev = r.setpoints.back().sample.pose.position;
  for (int k = 0; k < 2000; ++k) {
    r.step();
    max_step = std::max(max_step, (r.setpoints.back().sample.pose.position - prev).norm());
    prev = r.setpoints.back().sample.pose.position;
  }
  CHECK(max_step < 1e-7);  // ~3 um caught up over 1 s: well under 0.1 um per period
  u = sent(r, r.setpoints.back());
  CHECK(u.translation.y() == Approx(modelY(r.telescope->elevation)).margin(1e-10));
}

TEST_CASE("planner compensation: switched off, nothing moves until the next move",
          "[tcs][precision]") {
  Rig r(compensatedConfig());
  r.telescope = TelescopeInput{0.5, 293.15, false};
  r.enable();
  r.moveTo(user(0, 0, 0));
  const Pose before = r.setpoints.back().sample.pose;
  r.planner.setCompensationEnabled(false);
  r.run(1.0);
  CHECK((r.setpoints.back().sample.pose.position - before.position).norm() == 0);
  CHECK(!r.planner.status().compensation_enabled);
  CHECK(r.planner.status().compensation_frozen);
  r.moveTo(user(0, 0, 0));  // the next demand: the compensation blends away
  r.run(1.5);
  const UserPose u = sent(r, r.setpoints.back());
  CHECK(std::abs(u.translation.y()) < 1e-12);
  CHECK(r.planner.status().compensation.norm() == 0);
}

TEST_CASE("planner without compensation: unchanged, status says not configured",
          "[tcs][precision]") {
  Rig r;
  r.telescope = TelescopeInput{0.3, 280, true};
  r.enable();
  r.moveTo(user(1, 0, 0));
  CHECK(!r.planner.status().compensation_configured);
  const UserPose u = sent(r, r.setpoints.back());
  CHECK(u.translation.y() == Approx(0).margin(1e-12));
  PlannerConfig bad = compensatedConfig();
  bad.compensation->catch_up_time = -1;
  CHECK_THROWS_WITH(Planner(bad), Catch::Contains("catch_up_time"));
}

TEST_CASE("planner compensation: the SET_COMPENSATION command switches it without moving",
          "[tcs][precision]") {
  Rig r(compensatedConfig());
  r.telescope = TelescopeInput{0.5, 293.15, false};
  r.enable();
  r.moveTo(user(0, 0, 0));
  const Pose before = r.setpoints.back().sample.pose;
  Command off = r.cmd(CommandKind::SetCompensation);
  off.compensation_on = false;
  CHECK(r.sendResult(off) == AckResult::Completed);
  CHECK(!r.planner.status().compensation_enabled);
  r.run(0.5);
  CHECK((r.setpoints.back().sample.pose.position - before.position).norm() == 0);
  Command on = r.cmd(CommandKind::SetCompensation);
  on.compensation_on = true;
  CHECK(r.sendResult(on) == AckResult::Completed);
  r.run(0.5);
  CHECK((r.setpoints.back().sample.pose.position - before.position).norm() == 0);
  CHECK(r.planner.status().compensation_enabled);
  // Without a table it is refused and changes nothing.
  Rig plain;
  plain.enable();
  Command c = plain.cmd(CommandKind::SetCompensation);
  c.compensation_on = true;
  CHECK(plain.sendResult(c) == AckResult::Rejected);
  CHECK_THAT(plain.last(c.id)->reason, Catch::Contains("no look-up compensation"));
  CHECK(std::string(toString(CommandKind::SetCompensation)) == "SET_COMPENSATION");
}

TEST_CASE("planner compensation: a first TelescopeState under a holding hexapod moves nothing",
          "[tcs][precision]") {
  Rig r(compensatedConfig());
  r.enable();  // no telescope yet: nothing applied
  r.moveTo(user(0, 0, 0));
  const Pose before = r.setpoints.back().sample.pose;
  r.telescope = TelescopeInput{0.5, 293.15, false};
  r.run(1.0);
  CHECK((r.setpoints.back().sample.pose.position - before.position).norm() == 0);
  CHECK(r.planner.status().compensation_frozen);
  CHECK(r.planner.status().compensation.norm() == 0);
  // The next demand blends it in, with no step larger than a smooth blend's.
  r.moveTo(user(0, 0, 0));
  r.run(1.5);
  const UserPose u = sent(r, r.setpoints.back());
  CHECK(u.translation.y() == Approx(modelY(0.5)).margin(1e-10));
}
