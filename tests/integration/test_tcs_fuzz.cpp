// Fuzzed TCS input: thousands of random HexapodCommand and TrackTarget samples (kinds out of
// range, NaN / inf / huge numbers, empty or full-length senders, zero ids, expired deadlines)
// against the running system, enabled and holding. Every one is malformed, so: no service
// crashes or faults, nothing is accepted, the platform does not move, and a good command
// afterwards still works. Then a stream whose every sample is malformed: never followed.
#include "tcs_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <thread>

namespace hexapod {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Fuzzer {
  std::mt19937_64 rng;
  explicit Fuzzer(std::uint64_t seed) : rng(seed) {}
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
  double wild() {
    static const double v[] = {kNaN, kInf, -kInf, 1e308, -1e308, 4.9e-324,
                               -0.0, 1e6,  -1e6,  3.0,   0.0};
    return chance(0.7) ? v[pick(std::size(v))]
                       : std::uniform_real_distribution<double>(-10, 10)(rng);
  }
  double nonFinite() { return std::array<double, 3>{kNaN, kInf, -kInf}[pick(3)]; }
  std::string sender() {
    switch (pick(4)) {
      case 0:
        return "";
      case 1:
        return std::string(32, 'z');
      case 2:
        return "fuzz\xff\x01";
      default:
        return "fuzz";
    }
  }
};

}  // namespace

TEST_CASE("fuzzed commands and track samples: no crash, no fault, nothing moves",
          "[integration][tcs]") {
  constexpr int kDomain = 193;
  const std::uint64_t seed = 4242;
  test::System sys(kDomain, dds::ClockMode::Lockstep, "tcs-fuzz");
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
          msg::ACK_COMPLETED);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto truth0 = sys.monitor->truth();
  REQUIRE(truth0);

  auto cmd_out =
      sys.node->writer<msg::HexapodCommand>(dds::topic::kHexapodCommand, dds::qos::kCommand);
  auto track_out = sys.node->writer<msg::TrackTarget>(dds::topic::kTrackTarget, dds::qos::kCommand);
  std::mutex m;
  std::vector<msg::CommandAck> acks;
  auto ack_in = sys.node->reader<msg::CommandAck>(
      dds::topic::kCommandAck, dds::qos::kCommand,
      [&](const msg::CommandAck& a, const dds::fdds::SampleInfo&) {
        if (a.sender().to_string() != "fuzz-content") return;
        std::lock_guard<std::mutex> l(m);
        acks.push_back(a);
      });
  REQUIRE(
      dds::Monitor::waitUntil([&] { return cmd_out->matched() > 0 && track_out->matched() > 0; },
                              std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  Fuzzer fz(seed);
  INFO("seed " << seed);
  std::set<std::uint64_t> content_ids;  // well-addressed commands with malformed content
  constexpr int kSamples = 3000;
  for (int i = 0; i < kSamples; ++i) {
    if (fz.chance(0.3)) {
      msg::TrackTarget t;
      t.track_id(fz.chance(0.3) ? 0 : fz.rng());
      t.sender(fz.sender());
      t.seq(fz.rng());
      const std::uint64_t times[] = {0, ~0ull, dds::wallNs(), dds::wallNs() + 100'000'000,
                                     fz.rng()};
      t.target_time_ns(times[fz.pick(5)]);
      t.pose().translation_m({fz.wild(), fz.wild(), fz.wild()});
      t.pose().rotation_rad({fz.wild(), fz.wild(), fz.wild()});
      track_out->write(t);
    } else {
      msg::HexapodCommand c;
      const std::uint32_t kinds[] = {11, 12, 255, 0x7fffffff, 0xffffffff};
      c.kind(static_cast<msg::CommandKind>(fz.chance(0.2) ? kinds[fz.pick(5)] : fz.pick(11)));
      c.command_id(fz.rng() | 1);
      c.sender(fz.sender());
      c.send_time_ns(fz.chance(0.5) ? dds::wallNs() : fz.rng());
      c.valid_until_ns(0);
      c.target().translation_m({fz.wild(), fz.wild(), fz.wild()});
      c.target().rotation_rad({fz.wild(), fz.wild(), fz.wild()});
      c.pivot_m({fz.wild(), fz.wild(), fz.wild()});
      auto& l = c.limits();
      l.translation_velocity_mps(fz.wild());
      l.translation_acceleration_mps2(fz.wild());
      l.translation_jerk_mps3(fz.wild());
      l.rotation_velocity_radps(fz.wild());
      l.rotation_acceleration_radps2(fz.wild());
      l.rotation_jerk_radps3(fz.wild());
      l.workspace_translation_m({fz.wild(), fz.wild(), fz.wild()});
      l.workspace_rotation_rad(fz.wild());
      c.track_id(fz.rng());
      const auto kind = static_cast<std::uint32_t>(c.kind());
      const bool content_kind = kind == msg::CMD_MOVE_ABSOLUTE || kind == msg::CMD_MOVE_RELATIVE ||
                                kind == msg::CMD_SET_PIVOT || kind == msg::CMD_SET_LIMITS;
      if (content_kind && fz.chance(0.5)) {
        // Well addressed, malformed content: a non-finite value where the kind looks.
        c.sender("fuzz-content");
        c.command_id(1000000 + static_cast<std::uint64_t>(i));
        const double bad = fz.nonFinite();
        if (kind == msg::CMD_SET_PIVOT)
          c.pivot_m()[fz.pick(3)] = bad;
        else if (kind == msg::CMD_SET_LIMITS)
          c.limits().translation_velocity_mps(bad);
        else if (fz.chance(0.5))
          c.target().translation_m()[fz.pick(3)] = bad;
        else
          c.target().rotation_rad()[fz.pick(3)] = bad;
        content_ids.insert(c.command_id());
      } else {
        // Malformed envelope (any kind, even ABORT): no id, no sender, expired, or no such kind.
        switch (fz.pick(4)) {
          case 0:
            c.command_id(0);
            break;
          case 1:
            c.sender("");
            break;
          case 2:
            c.valid_until_ns(fz.chance(0.5) ? 1 : dds::wallNs() - 1'000'000'000);
            break;
          default:
            c.kind(static_cast<msg::CommandKind>(kinds[fz.pick(5)]));
        }
        if (c.sender().to_string() == "fuzz-content") c.sender("fuzz");
      }
      cmd_out->write(c);
    }
    // Paced so the reliable keep-last-32 queues do not simply overwrite most samples.
    if (i % 4 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::uint64_t t_end = dds::wallNs();
  std::this_thread::sleep_for(std::chrono::seconds(2));

  // Every service still runs, publishes Health after the fuzz and is not in FAULT.
  for (const char* s : {"hexapod_sim", "encoder_io", "state_estimator", "controller", "actuator_io",
                        "trajectory_planner"}) {
    INFO(s);
    CHECK(sys.group.running(s));
    const auto h = sys.monitor->health();
    const auto it = h.find(s);
    REQUIRE(it != h.end());
    CHECK(it->second.publish_time_ns() > t_end);
    CHECK(it->second.state() != msg::STATE_FAULT);
  }
  // Nothing was accepted; the content-malformed ones that were answered were rejected.
  {
    std::lock_guard<std::mutex> l(m);
    std::size_t rejected = 0;
    for (const auto& a : acks) {
      INFO("command " << a.command_id() << ": " << a.reason().to_string());
      CHECK(content_ids.count(a.command_id()) == 1);
      CHECK(a.result() == msg::ACK_REJECTED);
      rejected += a.result() == msg::ACK_REJECTED;
    }
    WARN(content_ids.size() << " well-addressed malformed commands, " << rejected
                            << " rejections received");
    CHECK(rejected > 0);
  }
  // The platform did not move (simulator truth), the loop is still closed.
  const auto truth1 = sys.monitor->truth();
  REQUIRE(truth1);
  const Vector6d d = difference(test::toPose(truth0->pose()), test::toPose(truth1->pose()));
  CHECK(d.head<3>().norm() < 1e-6);
  CHECK(d.tail<3>().norm() < 1e-6);
  const auto cmd = sys.monitor->command();
  REQUIRE(cmd);
  CHECK(cmd->mode() == msg::ACTUATOR_FORCE);
  // Malformed samples on the ACTIVE stream: every one non-finite, absurd, or timed in the
  // past / far future / out of order. None may be followed: the track ends without motion.
  {
    msg::HexapodCommand track;
    track.kind(msg::CMD_TRACK);
    track.track_id(777);
    const auto id = sys.monitor->send(track);
    msg::CommandAck first;
    REQUIRE(sys.monitor->waitAck(id, {msg::ACK_ACCEPTED}, std::chrono::seconds(10), &first));
    INFO(first.reason().to_string());
    REQUIRE(first.result() == msg::ACK_ACCEPTED);
    const auto before = sys.monitor->truth();
    REQUIRE(before);
    for (int i = 0; i < 500; ++i) {
      msg::TrackTarget t;
      t.track_id(777);
      t.sender("fuzz");
      t.seq(static_cast<std::uint64_t>(i));
      t.target_time_ns(dds::wallNs() + 200'000'000);
      t.pose().translation_m({0, 0, 0});
      t.pose().rotation_rad({0, 0, 0});
      switch (fz.pick(5)) {
        case 0:
          t.pose().translation_m()[fz.pick(3)] = fz.nonFinite();
          break;
        case 1:
          t.pose().rotation_rad()[fz.pick(3)] = fz.chance(0.5) ? fz.nonFinite() : 1e6;
          break;
        case 2:
          t.target_time_ns(dds::wallNs() - 10'000'000'000ull);
          break;  // 10 s ago
        case 3:
          t.target_time_ns(dds::wallNs() + 7'200'000'000'000ull);
          break;  // 2 h ahead
        default:
          t.target_time_ns(fz.chance(0.5) ? 0 : ~0ull);
      }
      track_out->write(t);
      if (i % 4 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    msg::CommandAck end;
    REQUIRE(sys.monitor->waitAck(id, {msg::ACK_COMPLETED}, std::chrono::seconds(20), &end));
    WARN("500 malformed samples on the active stream; the track ended "
         << (end.result() == msg::ACK_FAILED ? "FAILED: " : "") << end.reason().to_string());
    CHECK(end.result() == msg::ACK_FAILED);
    const auto after = sys.monitor->truth();
    REQUIRE(after);
    const Vector6d dt = difference(test::toPose(before->pose()), test::toPose(after->pose()));
    CHECK(dt.head<3>().norm() < 1e-6);
    CHECK(dt.tail<3>().norm() < 1e-6);
    const auto h = sys.monitor->health();
    REQUIRE(h.count("controller"));
    CHECK(h.at("controller").state() != msg::STATE_FAULT);
  }
  // And a good command still works.
  CHECK(sys.command(msg::CMD_MOVE_RELATIVE, {0.001, 0, 0}, {0, 0, 0}, std::chrono::seconds(60)) ==
        msg::ACK_COMPLETED);
}

}  // namespace hexapod
