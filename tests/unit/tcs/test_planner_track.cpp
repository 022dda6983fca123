// Planner tracking (a 20 Hz stream followed at 1 kHz, its end a controlled stop, bad samples)
// and fuzzing: random commands never throw and a rejected one never moves anything.
#include "test_planner_rig.hpp"

#include <random>

using namespace hexapod;
using namespace hexapod::test;

namespace {

/// A slow sky-like path in the user frame: a few mm of drift, ~1e-4 rad of tilt.
UserPose skyPath(double t) {
  UserPose u;
  u.translation = Eigen::Vector3d(2e-3 * std::sin(0.1 * t), 1.5e-3 * (1 - std::cos(0.07 * t)),
                                  1e-3 * std::sin(0.05 * t));
  u.rotation = Eigen::Vector3d(1e-4 * std::sin(0.08 * t), -8e-5 * std::sin(0.06 * t),
                               5e-5 * (1 - std::cos(0.1 * t)));
  return u;
}

/// Feeds the stream `lead` s ahead of the planner clock at `rate` Hz from t0 until t_end.
struct Feeder {
  std::uint64_t track_id = 3, seq = 0;
  double next = 0, rate = 20, lead = 0.1, t_end = 1e9;
  std::vector<std::string> refused;
  void feed(Rig& r, const std::function<UserPose(double)>& path) {
    while (next <= r.t + lead && next <= t_end) {
      const std::string why = r.planner.track(TrackSample{track_id, ++seq, next, path(next)}, r.t);
      if (!why.empty()) refused.push_back(why);
      next += 1.0 / rate;
    }
  }
};

}  // namespace

TEST_CASE("planner: tracking follows a 20 Hz stream and its end is a controlled stop",
          "[tcs][planner][track]") {
  Rig r;
  r.enable();
  Command c = r.cmd(CommandKind::Track);
  c.track_id = 3;
  Feeder f;
  f.next = r.t;
  f.t_end = r.t + 20;
  REQUIRE(r.sendResult(c) == A::Accepted);
  const UserFrame frame(r.cfg.geometry.home, r.cfg.geometry.pivot);
  double worst_t = 0, worst_r = 0, t_following = 0;
  while (r.t < f.t_end + 3 && !r.finalAck(c.id)) {
    f.feed(r, skyPath);
    r.step();
    if (r.t > 2 && r.t < f.t_end) {  // after the fade-in
      t_following = r.t;
      const Pose want = frame.toBase(skyPath(r.t - kDt));
      const Pose& got = r.setpoints.back().sample.pose;
      worst_t = std::max(worst_t, (got.toBase(frame.pivot()) - want.toBase(frame.pivot())).norm());
      worst_r = std::max(worst_r, rotationDistance(got, want));
    }
  }
  INFO("state " << toString(r.planner.state()) << " t " << r.t << " stream end " << f.t_end);
  std::string ev;
  for (const auto& e : r.events)
    ev += std::string(toString(e.to)) + " at " + std::to_string(e.time) + ": " + e.text + "\n";
  INFO(ev);
  CHECK(f.refused.empty());
  CHECK(t_following > 19);
  CHECK(worst_t < 1e-7);
  CHECK(worst_r < 1e-7);
  REQUIRE(r.finalAck(c.id));
  CHECK(r.last(c.id)->result == A::Completed);
  CHECK(contains(r.last(c.id)->reason, "controlled stop"));
  CHECK(r.planner.state() == S::EnabledIdle);
  // The stop decelerates: no velocity jump anywhere (accel limit 0.02 m/s^2), ends at rest.
  double jump = 0;
  const auto& sp = r.setpoints;
  for (std::size_t i = 2; i < sp.size(); ++i) {
    const Eigen::Vector3d a = sp[i - 2].sample.pose.toBase(frame.pivot()),
                          b = sp[i - 1].sample.pose.toBase(frame.pivot()),
                          d = sp[i].sample.pose.toBase(frame.pivot());
    jump = std::max(jump, ((d - b) - (b - a)).norm() / (kDt * kDt));
  }
  CHECK(jump < 0.02);
  CHECK(sp.back().sample.velocity.norm() < 1e-12);
}

TEST_CASE(
    "planner: the end of a stream is a controlled stop whatever its phase to the control period",
    "[tcs][planner][track]") {
  // The stream's last sample falls anywhere within a control period.
  for (const double offset : {0.0, 0.0002, 0.0005, 0.0007, 0.00099}) {
    Rig r;
    r.enable();
    Command c = r.cmd(CommandKind::Track);
    c.track_id = 3;
    Feeder f;
    f.next = r.t + offset;
    f.t_end = r.t + 3;
    REQUIRE(r.sendResult(c) == A::Accepted);
    auto fast = [](double t) { return user(5 * std::sin(0.5 * t), 0, 0); };  // 2.5 mm/s
    while (r.t < f.t_end + 3 && !r.finalAck(c.id)) {
      f.feed(r, fast);
      r.step();
    }
    REQUIRE(r.finalAck(c.id));
    CHECK(r.last(c.id)->result == A::Completed);
    r.run(2);
    double jump = 0;
    const auto& sp = r.setpoints;
    const Eigen::Vector3d piv = r.cfg.geometry.pivot;
    for (std::size_t i = 2; i < sp.size(); ++i) {
      const Eigen::Vector3d a = sp[i - 2].sample.pose.toBase(piv),
                            b = sp[i - 1].sample.pose.toBase(piv),
                            d = sp[i].sample.pose.toBase(piv);
      jump = std::max(jump, ((d - b) - (b - a)).norm() / (kDt * kDt));
    }
    INFO("offset " << offset);
    CHECK(jump < 0.02);
    CHECK(r.planner.state() == S::EnabledIdle);
    CHECK(sp.back().sample.velocity.norm() < 1e-12);
  }
}

TEST_CASE("planner: the stream fades in from the held pose without a jump",
          "[tcs][planner][track]") {
  Rig r;
  r.enable();
  r.moveTo(user(3, 0, 0));
  Command c = r.cmd(CommandKind::Track);
  c.track_id = 3;
  REQUIRE(r.sendResult(c) == A::Accepted);
  Feeder f;
  f.next = r.t;
  f.t_end = r.t + 6;
  const std::size_t from = r.setpoints.size();
  while (r.t < f.t_end) {
    f.feed(r, skyPath);  // starts 3 mm away
    r.step();
  }
  double worst = 0;
  const Eigen::Vector3d piv = r.cfg.geometry.pivot;
  for (std::size_t i = from + 2; i < r.setpoints.size(); ++i) {
    const auto& sp = r.setpoints;
    const Eigen::Vector3d a = sp[i - 2].sample.pose.toBase(piv),
                          b = sp[i - 1].sample.pose.toBase(piv), d = sp[i].sample.pose.toBase(piv);
    worst = std::max(worst, ((d - b) - (b - a)).norm() / (kDt * kDt));
  }
  CHECK(worst < 0.02);
  const Pose want = UserFrame(r.cfg.geometry.home, piv).toBase(skyPath(r.t - kDt));
  CHECK((r.setpoints.back().sample.pose.toBase(piv) - want.toBase(piv)).norm() < 1e-7);
}

TEST_CASE("planner: bad streams are refused, an out-of-workspace one fails the track",
          "[tcs][planner][track]") {
  Rig r;
  r.enable();
  SECTION("no samples: the track fails after the timeout, nothing moved") {
    Command c = r.cmd(CommandKind::Track);
    c.track_id = 5;
    REQUIRE(r.sendResult(c) == A::Accepted);
    REQUIRE(r.runUntil([&] { return r.finalAck(c.id); }, 2));
    CHECK(r.last(c.id)->result == A::Failed);
    CHECK(contains(r.last(c.id)->reason, "no sample"));
    CHECK(r.planner.state() == S::EnabledIdle);
  }
  SECTION("track_id 0, another stream, non-finite and stale samples") {
    Command c = r.cmd(CommandKind::Track);
    c.track_id = 0;
    CHECK(r.sendResult(c) == A::Rejected);
    c = r.cmd(CommandKind::Track);
    c.track_id = 5;
    REQUIRE(r.sendResult(c) == A::Accepted);
    CHECK_FALSE(r.planner.track(TrackSample{6, 1, r.t + 0.05, UserPose{}}, r.t).empty());
    UserPose nan;
    nan.translation.x() = std::nan("");
    CHECK_FALSE(r.planner.track(TrackSample{5, 1, r.t + 0.05, nan}, r.t).empty());
    CHECK_FALSE(r.planner.track(TrackSample{5, 2, r.t - 5, UserPose{}}, r.t).empty());
    CHECK(r.planner.state() == S::Tracking);
  }
  SECTION("a sample outside the workspace stops the track and names the limit") {
    Command c = r.cmd(CommandKind::Track);
    c.track_id = 5;
    REQUIRE(r.sendResult(c) == A::Accepted);
    Feeder f;
    f.track_id = 5;
    f.next = r.t;
    auto path = [&](double t) { return user(t > 3 ? 150 : 0, 0, 0); };
    while (r.t < 5 && !r.finalAck(c.id)) {
      f.feed(r, path);
      r.step();
    }
    REQUIRE(r.finalAck(c.id));
    CHECK(r.last(c.id)->result == A::Failed);
    CHECK(contains(r.last(c.id)->reason, "outside the workspace"));
    CHECK(!f.refused.empty());
    REQUIRE(r.runUntil([&] { return r.planner.state() == S::EnabledIdle; }, 5));
    CHECK(r.planner.status().commanded.translation.norm() < 1e-9);  // never went there
  }
}

TEST_CASE("planner: samples sent before their TRACK command are kept", "[tcs][planner][track]") {
  Rig r;
  r.enable();
  for (int i = 0; i < 4; ++i)
    r.planner.track(TrackSample{8, std::uint64_t(i + 1), r.t + 0.05 * i, UserPose{}}, r.t);
  Command c = r.cmd(CommandKind::Track);
  c.track_id = 8;
  REQUIRE(r.sendResult(c) == A::Accepted);
  r.run(0.01);
  CHECK(r.setpoints.back().in_motion);  // following (a zero path), not waiting
}

TEST_CASE("planner: fuzzed commands never throw, and a rejected one moves nothing",
          "[tcs][planner][fuzz]") {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-1, 1);
  auto wild = [&]() -> double {
    switch (rng() % 8) {
      case 0:
        return std::nan("");
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -1e300;
      case 3:
        return 0;
      case 4:
        return 1e-3 * u(rng);
      default:
        return 0.05 * u(rng);
    }
  };
  Rig r;
  r.record = false;
  r.enable();
  for (int i = 0; i < 3000; ++i) {
    Command c;
    c.id = rng() % 5 == 0 ? 0 : r.next_id++;
    c.sender = rng() % 7 == 0 ? "" : "fuzz";
    c.kind = static_cast<CommandKind>(static_cast<int>(rng() % 14) - 1);  // includes -1, 11, 12
    c.valid_until = rng() % 4 == 0 ? wild() : 0;
    c.target.translation = Eigen::Vector3d(wild(), wild(), wild());
    c.target.rotation = Eigen::Vector3d(0.1 * wild(), 0.1 * wild(), 0.1 * wild());
    c.pivot = Eigen::Vector3d(wild(), wild(), wild());
    c.limits.motion.translation = {wild(), wild(), wild()};
    c.limits.motion.rotation = {wild(), wild(), wild()};
    c.limits.workspace.translation_half_range = Eigen::Vector3d(wild(), wild(), wild());
    c.limits.workspace.max_rotation = wild();
    c.track_id = rng() % 3;
    const Status before = r.planner.status();
    const auto state = r.planner.state();
    std::vector<Ack> acks;
    REQUIRE_NOTHROW(acks = r.send(c));
    REQUIRE(!acks.empty());
    if (acks.front().result == A::Rejected) {
      REQUIRE(r.planner.state() == state);
      const Status after = r.planner.status();
      REQUIRE(after.target.translation == before.target.translation);
      REQUIRE(after.active_command_id == before.active_command_id);
    }
    REQUIRE_NOTHROW(r.planner.track(TrackSample{rng() % 3, rng(), r.t + wild(), c.target}, r.t));
    const int n = static_cast<int>(rng() % 50);
    for (int k = 0; k < n; ++k) REQUIRE_NOTHROW(r.step());
    const SetpointOut sp = r.planner.step(
        PlannerInputs{r.t, r.estimate, false, "", std::nullopt, std::nullopt, std::nullopt});
    REQUIRE(sp.sample.pose.position.allFinite());
    REQUIRE(sp.sample.velocity.allFinite());
    if (r.planner.state() == S::Disabled && rng() % 3 == 0) r.send(r.cmd(CommandKind::Enable));
    if (r.planner.state() == S::Fault) r.send(r.cmd(CommandKind::ClearFault));
  }
}
