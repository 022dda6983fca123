// The clock offset a service sees against its peers' heartbeats (hexapod/dds/clock_offsets.hpp):
// wall_now - peer stamp at arrival, the smallest of recent heartbeats per peer (latency spikes
// filtered), the worst peer reported, a warning above the bound only.
#include "hexapod/dds/clock_offsets.hpp"

#include <catch2/catch.hpp>

using hexapod::dds::ClockOffsets;

TEST_CASE("clock offsets: worst peer, latency spikes filtered, warning above the bound",
          "[run][clock]") {
  ClockOffsets c(0.005, 4);
  CHECK(c.worst().peer.empty());
  CHECK_FALSE(c.worst().warning);
  const std::uint64_t t = 1'700'000'000'000'000'000ull;
  // controller: its clock 1 ms behind ours, 0.2 ms latency, one 30 ms spike.
  c.onHeartbeat("controller", t - 1'200'000, t);
  c.onHeartbeat("controller", t + 100'000'000 - 31'200'000, t + 100'000'000);
  CHECK(c.worst().peer == "controller");
  CHECK(c.worst().offset_s == Approx(0.0012));
  CHECK_FALSE(c.worst().warning);
  // planner: its clock 20 ms ahead of ours (a negative figure).
  c.onHeartbeat("trajectory_planner", t + 20'000'000, t);
  CHECK(c.worst().peer == "trajectory_planner");
  CHECK(c.worst().offset_s == Approx(-0.02));
  CHECK(c.worst().warning);
  // It stops: its figures go with it.
  c.forget("trajectory_planner");
  CHECK(c.worst().peer == "controller");
  CHECK_FALSE(c.worst().warning);
  // The window: old heartbeats fall out (4 spikes left: now above the bound).
  for (int i = 0; i < 4; ++i) c.onHeartbeat("controller", t, t + 10'000'000);
  CHECK(c.worst().offset_s == Approx(0.01));
  CHECK(c.worst().warning);
}
