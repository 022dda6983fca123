// Garbage on the loop topics (issue 13, fuzzed_loop_samples): while the real system holds in
// lockstep, a second participant (this test) writes 1000 garbage Setpoint and 1000 garbage
// PlatformState samples (NaN, inf, huge, random bytes as doubles, old and far-future
// sequences). None may be applied: the controller's refusal count rises in its Health text, it
// stays enabled, the simulator's true pose stays within 10 um / 10 urad of where it was, and a
// TCS move completes afterwards. Lockstep: nothing asserted depends on how busy the machine is.
#include "system_fixture.hpp"

#include "hexapod/dds/topics.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>
#include <regex>
#include <thread>

namespace hexapod {

namespace {

/// "refused N setpoints, M states" from the controller's Health text (0, 0 when absent).
std::pair<long, long> refusals(const dds::Monitor& m) {
  const auto h = m.health();
  const auto it = h.find("controller");
  if (it == h.end()) return {0, 0};
  std::smatch r;
  const std::string text = it->second.text().to_string();
  if (!std::regex_search(text, r, std::regex(R"(refused (\d+) setpoints, (\d+) states)")))
    return {0, 0};
  return {std::stol(r[1]), std::stol(r[2])};
}

}  // namespace

TEST_CASE("garbage Setpoint and PlatformState samples from a second writer: none applied",
          "[integration][faults]") {
  test::System sys(168, dds::ClockMode::Lockstep, "fuzz-loop");
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.enableAndWaitForForce());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // settled on its setpoint
  const auto t0 = sys.monitor->truth();
  REQUIRE(t0);
  const Pose start = test::toPose(t0->pose());

  auto sp_out = sys.node->writer<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop);
  auto st_out = sys.node->writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // matched
  std::mt19937_64 rng(13);
  auto garbage = [&](int k) {
    double d = 0;
    const std::uint64_t bits = rng();
    switch (k % 5) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -1e300;
      case 3:
        std::memcpy(&d, &bits, sizeof d);
        return d;
      default:
        return 1.2 + 1e-4 * static_cast<double>(bits % 4000);  // plausible lengths
    }
  };
  double worst_um = 0, worst_urad = 0;
  auto watch = [&] {
    if (const auto t = sys.monitor->truth()) {
      const Vector6d e = difference(test::toPose(t->pose()), start);
      worst_um = std::max(worst_um, 1e6 * e.head<3>().norm());
      worst_urad = std::max(worst_urad, 1e6 * e.tail<3>().norm());
    }
  };
  for (int k = 0; k < 1000; ++k) {
    const auto now = sys.monitor->state();
    const std::uint64_t seq = now ? now->header().source_seq() : 0;
    msg::Setpoint sp;
    msg::PlatformState st;
    // Old, repeated, next and far-future sequences.
    const std::uint64_t seqs[] = {seq - 1 - rng() % 1000, seq, seq + 1, seq + 1'000'000 + rng()};
    sp.header().source_seq(seqs[k % 4]);
    st.header().source_seq(seqs[(k + 1) % 4]);
    st.header().source_time_ns(k % 2 ? dds::wallNs() + 3'600'000'000'000ull : 0);  // future
    sp.enable(k % 3 != 0);
    st.valid(k % 7 != 0);
    for (int n = 0; n < 6; ++n) {
      sp.sensor_lengths_m()[n] = garbage(k + n);
      sp.sensor_velocity_mps()[n] = garbage(k + n + 1);
      st.sensor_lengths_m()[n] = garbage(k + n + 2);
    }
    for (int i = 0; i < 3; ++i) {
      sp.pose().position_m()[i] = garbage(k + i);
      st.pose().position_m()[i] = garbage(k + i + 1);
    }
    for (int i = 0; i < 4; ++i) {
      sp.pose().quaternion()[i] = garbage(k + i + 2);
      st.pose().quaternion()[i] = garbage(k + i + 3);
    }
    sp_out->write(sp);
    st_out->write(st);
    if (k % 10 == 9) {
      watch();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // best effort: do not drop
    }
  }
  // The refusal count is rewritten at most once a second.
  std::pair<long, long> counted{0, 0};
  dds::Monitor::waitUntil(
      [&] {
        watch();
        counted = refusals(*sys.monitor);
        return counted.first >= 900 && counted.second >= 900;
      },
      std::chrono::seconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  watch();
  INFO("refused " << counted.first << " setpoints, " << counted.second << " states; worst "
                  << worst_um << " um, " << worst_urad << " urad");
  // Best effort over loopback may lose a few; none was applied.
  CHECK(counted.first >= 900);
  CHECK(counted.second >= 900);
  CHECK(worst_um <= 10);
  CHECK(worst_urad <= 10);
  const auto health = sys.monitor->health();
  REQUIRE(health.count("controller"));
  CHECK(health.at("controller").state() == msg::STATE_ENABLED);

  // And the loop still answers the TCS.
  CHECK(sys.command(msg::CMD_MOVE_RELATIVE, {0.001, 0, 0}, {0, 0, 0}) == msg::ACK_COMPLETED);
  const auto t1 = sys.monitor->truth();
  REQUIRE(t1);
  const Vector6d moved = difference(test::toPose(t1->pose()), start);
  CHECK(moved.head<3>().norm() == Approx(0.001).margin(2e-5));
}

}  // namespace hexapod
