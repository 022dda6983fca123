// Planner state machine: every command kind in every state, every rejection reason, and the
// config checks. A rejected command must leave state, target and setpoint as they were.
#include "test_planner_rig.hpp"

#include <map>

using namespace hexapod;
using namespace hexapod::test;

namespace {

/// Brings a fresh rig into `s`.
void reach(Rig& r, PlannerState s) {
  if (s == PlannerState::Disabled) return r.step();
  r.enable();
  switch (s) {
    case PlannerState::Moving:
      REQUIRE(r.sendResult(r.move(user(50, 0, 0))) == AckResult::Accepted);
      r.run(0.5);
      break;
    case PlannerState::Tracking: {
      Command c = r.cmd(CommandKind::Track);
      c.track_id = 7;
      REQUIRE(r.sendResult(c) == AckResult::Accepted);
      r.step();
      break;
    }
    case PlannerState::Stopping:
      REQUIRE(r.sendResult(r.move(user(50, 0, 0))) == AckResult::Accepted);
      r.run(1.0);
      REQUIRE(r.sendResult(r.cmd(CommandKind::Stop)) == AckResult::Accepted);
      r.step();
      break;
    case PlannerState::Fault:
      r.controller_fault = true;  // the estimate stays valid: CLEAR_FAULT can succeed
      r.run(0.2);
      r.controller_fault = false;
      break;
    default:
      break;
  }
  REQUIRE(r.planner.state() == s);
}

Command example(Rig& r, CommandKind k) {
  Command c = r.cmd(k);
  c.target = user(5, 0, 0, 0.1);
  c.pivot = Eigen::Vector3d(0, 0, 0.4);
  c.limits.motion.translation.velocity = 0.005;
  c.track_id = 9;
  return c;
}

constexpr S kStates[] = {S::Disabled, S::EnabledIdle, S::Moving,
                         S::Tracking, S::Stopping,    S::Fault};

// First ack of each command kind in each state (order of kStates).
const std::map<CommandKind, std::array<A, 6>>& expected() {
  static const std::map<CommandKind, std::array<A, 6>> m = {
      {CommandKind::Enable,
       {A::Completed, A::Completed, A::Completed, A::Completed, A::Completed, A::Rejected}},
      {CommandKind::Disable,
       {A::Completed, A::Completed, A::Accepted, A::Accepted, A::Accepted, A::Rejected}},
      {CommandKind::MoveAbsolute,
       {A::Rejected, A::Accepted, A::Accepted, A::Rejected, A::Rejected, A::Rejected}},
      {CommandKind::MoveRelative,
       {A::Rejected, A::Accepted, A::Accepted, A::Rejected, A::Rejected, A::Rejected}},
      {CommandKind::Home,
       {A::Rejected, A::Accepted, A::Accepted, A::Rejected, A::Rejected, A::Rejected}},
      {CommandKind::Stop,
       {A::Completed, A::Completed, A::Accepted, A::Accepted, A::Accepted, A::Completed}},
      {CommandKind::Abort,
       {A::Completed, A::Completed, A::Completed, A::Completed, A::Completed, A::Completed}},
      {CommandKind::ClearFault,
       {A::Rejected, A::Rejected, A::Rejected, A::Rejected, A::Rejected, A::Completed}},
      {CommandKind::SetPivot,
       {A::Completed, A::Completed, A::Rejected, A::Rejected, A::Rejected, A::Completed}},
      {CommandKind::SetLimits,
       {A::Completed, A::Completed, A::Rejected, A::Rejected, A::Rejected, A::Completed}},
      {CommandKind::Track,
       {A::Rejected, A::Accepted, A::Rejected, A::Rejected, A::Rejected, A::Rejected}},
  };
  return m;
}

}  // namespace

TEST_CASE("planner: every command kind in every state", "[tcs][planner]") {
  for (const auto& [kind, results] : expected()) {
    for (int i = 0; i < 6; ++i) {
      const S s = kStates[i];
      DYNAMIC_SECTION(toString(kind) << " in " << toString(s)) {
        Rig r;
        reach(r, s);
        const Status before = r.planner.status();
        const Command c = example(r, kind);
        const auto all = r.send(c);
        // The command's own first ack (a running move's FAILED may come before it).
        std::vector<Ack> acks;
        for (const auto& a : all)
          if (a.command_id == c.id) acks.push_back(a);
        REQUIRE(!acks.empty());
        INFO(acks.front().reason);
        CHECK(acks.front().result == results[i]);
        if (acks.front().result == A::Rejected) {
          CHECK(!acks.front().reason.empty());
          CHECK(r.planner.state() == s);
          const Status after = r.planner.status();
          CHECK(after.target.translation == before.target.translation);
          CHECK(after.pivot == before.pivot);
          CHECK(after.limits.motion.translation.velocity ==
                before.limits.motion.translation.velocity);
        }
        if (kind == CommandKind::Abort)
          CHECK(r.planner.state() == (s == S::Fault ? S::Fault : S::Disabled));
        if (kind == CommandKind::Abort)
          CHECK_FALSE(r.planner
                          .step(PlannerInputs{r.t, r.estimate, false, "", std::nullopt,
                                              std::nullopt, std::nullopt})
                          .enable);
        // Whatever was accepted ends: every command gets a final ack within 30 s.
        r.runUntil([&] { return r.finalAck(acks.front().command_id); }, 30);
        CHECK(r.finalAck(acks.front().command_id));
      }
    }
  }
}

TEST_CASE("planner: malformed, duplicate, stale and unknown commands are rejected with a reason",
          "[tcs][planner]") {
  Rig r;
  r.enable();
  r.run(1.0);  // valid_until <= 0 means "no deadline": let the clock pass 0.5 s
  auto reason = [&](const Command& c) {
    const auto state = r.planner.state();
    const auto a = r.send(c);
    REQUIRE(a.size() == 1);
    INFO(a[0].reason);
    CHECK(a[0].result == A::Rejected);
    CHECK(r.planner.state() == state);
    return a[0].reason;
  };
  Command c = r.move(user(1, 0, 0));
  c.id = 0;
  CHECK(contains(reason(c), "command_id 0"));
  c = r.move(user(1, 0, 0));
  c.sender.clear();
  CHECK(contains(reason(c), "sender"));
  c = r.move(user(1, 0, 0));
  c.valid_until = r.t - 0.5;
  CHECK(contains(reason(c), "too late"));
  c = r.move(user(1, 0, 0));
  c.valid_until = std::nan("");
  CHECK(contains(reason(c), "valid_until"));
  c = r.cmd(static_cast<CommandKind>(42));
  CHECK(contains(reason(c), "unknown command kind 42"));
  c = r.move(user(1, 0, 0));
  c.target.rotation.y() = std::numeric_limits<double>::infinity();
  CHECK(contains(reason(c), "not finite"));
  c = r.move(user(150, 0, 0));  // box +-100 mm
  const std::string box = reason(c);
  CHECK(contains(box, "workspace"));
  CHECK(contains(box, "150.000 mm"));
  c = r.move(user(0, 0, 0, 0, 3));  // 2 deg
  CHECK(contains(reason(c), "rotation"));
  c = r.move(user(1e9, 0, 0));
  CHECK(contains(reason(c), "workspace"));
  // A deadline in the future is fine, and the same id again is a duplicate.
  c = r.move(user(1, 0, 0));
  c.valid_until = r.t + 1;
  CHECK(r.sendResult(c) == A::Accepted);
  CHECK(contains(reason(c), "duplicate"));
  CHECK(r.planner.state() == S::Moving);
}

TEST_CASE("planner: enable needs an estimate and starts where the platform is", "[tcs][planner]") {
  Rig r;
  r.estimate_valid = false;
  r.step();
  const auto a = r.send(r.cmd(CommandKind::Enable));
  CHECK(a.at(0).result == A::Rejected);
  CHECK(contains(a.at(0).reason, "estimate"));
  Pose away = r.cfg.geometry.home;
  away.position.x() += 0.003;
  r.estimate = away;
  r.estimate_valid = true;
  r.step();
  REQUIRE(r.sendResult(r.cmd(CommandKind::Enable)) == A::Completed);
  const SetpointOut sp =
      r.planner.step(PlannerInputs{r.t, away, false, "", std::nullopt, std::nullopt, std::nullopt});
  CHECK(sp.enable);
  CHECK((sp.sample.pose.position - away.position).norm() < 1e-12);
  CHECK(r.planner.status().target.translation.x() == Approx(0.003));
}

TEST_CASE("planner: abort lets go at once; a lost estimate or a controller fault is a FAULT",
          "[tcs][planner]") {
  SECTION("abort") {
    Rig r;
    r.enable();
    const auto m = r.move(user(30, 0, 0));
    REQUIRE(r.sendResult(m) == A::Accepted);
    r.run(0.5);
    REQUIRE(r.sendResult(r.cmd(CommandKind::Abort)) == A::Completed);
    CHECK(r.last(m.id)->result == A::Failed);
    CHECK(contains(r.last(m.id)->reason, "aborted"));
    r.step();
    CHECK_FALSE(r.setpoints.back().enable);
    CHECK(r.planner.state() == S::Disabled);
    CHECK(r.sendResult(r.cmd(CommandKind::Abort)) == A::Completed);  // twice is harmless
  }
  SECTION("estimate lost") {
    Rig r;
    r.enable();
    const auto m = r.move(user(30, 0, 0));
    REQUIRE(r.sendResult(m) == A::Accepted);
    r.run(0.3);
    r.estimate_valid = false;
    r.run(0.05);
    CHECK(r.planner.state() == S::Moving);  // within estimate_timeout (0.1 s)
    r.run(0.1);
    CHECK(r.planner.state() == S::Fault);
    CHECK_FALSE(r.setpoints.back().enable);
    CHECK(contains(r.last(m.id)->reason, "estimate"));
    REQUIRE(r.planner.status().faults.size() == 1);
    CHECK(contains(r.planner.status().faults[0], "state_estimator"));
    const auto cf = r.send(r.cmd(CommandKind::ClearFault));
    CHECK(cf.at(0).result == A::Rejected);
    CHECK(contains(cf.at(0).reason, "estimate"));
    r.estimate_valid = true;
    r.step();
    REQUIRE(r.sendResult(r.cmd(CommandKind::ClearFault)) == A::Completed);
    CHECK(r.planner.state() == S::Disabled);
    CHECK(r.planner.status().faults.empty());
  }
  SECTION("controller fault, believed after the grace period") {
    Rig r;
    r.controller_fault = true;  // latched from before: the enable edge clears it
    r.step();
    REQUIRE(r.sendResult(r.cmd(CommandKind::Enable)) == A::Completed);
    r.run(0.02);
    r.controller_fault = false;
    r.run(0.1);
    CHECK(r.planner.state() == S::EnabledIdle);
    r.controller_fault = true;
    r.step();
    CHECK(r.planner.state() == S::Fault);
    CHECK(contains(r.planner.status().faults.at(0), "controller: following error"));
  }
}

TEST_CASE("planner: SET_PIVOT changes the user frame, SET_LIMITS the limits, within the hard ones",
          "[tcs][planner]") {
  Rig r;
  r.enable();
  r.moveTo(user(10, 0, 0));
  Command p = r.cmd(CommandKind::SetPivot);
  p.pivot = Eigen::Vector3d(0.1, 0, 0.5);
  REQUIRE(r.sendResult(p) == A::Completed);
  // Same platform pose, new pivot: its user translation changes by (R - I) dp = 0 at R = I.
  CHECK(r.planner.status().pivot == p.pivot);
  const auto rot = r.move(user(10, 0, 0, 0, 0, 1));
  REQUIRE(r.sendResult(rot) == A::Accepted);
  REQUIRE(r.runUntil([&] { return r.finalAck(rot.id); }, 30));
  const Pose end = r.setpoints.back().sample.pose;
  const Pose home = r.cfg.geometry.home;
  CHECK((end.toBase(p.pivot) - (home.toBase(p.pivot) + Eigen::Vector3d(0.01, 0, 0))).norm() < 1e-9);
  p = r.cmd(CommandKind::SetPivot);
  p.pivot = Eigen::Vector3d(0, 0, std::nan(""));
  CHECK(r.sendResult(p) == A::Rejected);
  p = r.cmd(CommandKind::SetPivot);
  p.pivot = Eigen::Vector3d(0, 0, 50);
  CHECK(r.sendResult(p) == A::Rejected);

  Command l = r.cmd(CommandKind::SetLimits);
  l.limits.motion.translation.velocity = 0.05;  // hard 0.02
  auto a = r.send(l);
  CHECK(a.at(0).result == A::Rejected);
  CHECK(contains(a.at(0).reason, "translation velocity"));
  CHECK(contains(a.at(0).reason, "hard limit"));
  l = r.cmd(CommandKind::SetLimits);
  l.limits.workspace.max_rotation = std::nan("");
  CHECK(r.sendResult(l) == A::Rejected);
  l = r.cmd(CommandKind::SetLimits);
  l.limits.workspace.translation_half_range = Eigen::Vector3d(0.005, 0, 0);  // current x is 10 mm
  a = r.send(l);
  CHECK(a.at(0).result == A::Rejected);
  CHECK(contains(a.at(0).reason, "outside the new workspace"));
  l = r.cmd(CommandKind::SetLimits);
  l.limits.motion.translation.velocity = 0.02;
  l.limits.workspace.translation_half_range = Eigen::Vector3d(0.15, 0, 0);
  REQUIRE(r.sendResult(l) == A::Completed);
  const auto lim = r.planner.status().limits;
  CHECK(lim.motion.translation.velocity == 0.02);
  CHECK(lim.motion.translation.acceleration ==
        r.cfg.initial_limits.motion.translation.acceleration);  // 0 kept
  CHECK(lim.workspace.translation_half_range.x() == 0.15);
  CHECK(lim.workspace.translation_half_range.y() == 0.1);
  CHECK(r.sendResult(r.move(user(140, 0, 0))) == A::Accepted);
}

TEST_CASE("planner: events on every state change, in a consistent chain", "[tcs][planner]") {
  Rig r;
  r.enable();
  r.moveTo(user(5, 0, 0));
  const auto m = r.move(user(20, 0, 0));
  r.send(m);
  r.run(0.5);
  r.send(r.cmd(CommandKind::Stop));
  r.run(5);
  r.send(r.cmd(CommandKind::Disable));
  r.step();
  REQUIRE(r.events.size() >= 5);
  CHECK(r.events.front().from == S::Disabled);
  for (std::size_t i = 1; i < r.events.size(); ++i) {
    CHECK(r.events[i].from == r.events[i - 1].to);
    CHECK(r.events[i].from != r.events[i].to);
    CHECK(r.events[i].time >= r.events[i - 1].time);
  }
  CHECK(r.events.back().to == r.planner.state());
}

TEST_CASE("planner: the configuration is checked, naming the field", "[tcs][planner]") {
  auto fails = [](const PlannerConfig& c, const std::string& field) {
    try {
      Planner p(c);
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      return contains(e.what(), field);
    }
    return false;
  };
  PlannerConfig c = rigConfig();
  c.hard_limits.motion.rotation.jerk = 0;
  CHECK(fails(c, "hard_limits.motion.rotation.jerk"));
  c = rigConfig();
  c.initial_limits.motion.translation.velocity = 1;
  CHECK(fails(c, "initial_limits.motion.translation.velocity"));
  c = rigConfig();
  c.hard_limits.workspace.max_rotation = 1;
  CHECK(fails(c, "hard_limits.workspace.max_rotation"));
  c = rigConfig();
  c.in_position_translation = std::nan("");
  CHECK(fails(c, "in_position_translation"));
  c = rigConfig();
  c.tracking.max_extrapolation = 2 * c.tracking.timeout;
  CHECK(fails(c, "tracking.max_extrapolation"));
  CHECK_NOTHROW(Planner(rigConfig()));
}
