// The realtime benchmark's machine-floor probe: how it counts missed periods, and that the
// threads record and stop, and when a floor is judged too slow for the loop. Nothing here asserts
// on how late this machine is.
#include "hexapod/probe/timer_probe.hpp"

#include "hexapod/dds/cpu.hpp"

#include <catch2/catch.hpp>

#include <thread>

using Catch::Matchers::WithinAbs;
using hexapod::probe::rateProblem;
using hexapod::probe::summarizeLateness;
using hexapod::probe::TimerFloor;
using hexapod::probe::TimerProbe;

TEST_CASE(
    "a wake later than one period counts as a missed period, one exactly a period late does not",
    "[bench]") {
  // A 3 ms stall seen as deadlines advance by whole periods: 3000, 2000, 1000 us late.
  const auto f = summarizeLateness({10, 20, 3000, 2000, 1000, 5, 1000.5, 40}, 1000);
  CHECK(f.wakes == 8);
  CHECK(f.late == 3);
  CHECK_THAT(f.late_fraction, WithinAbs(3.0 / 8.0, 1e-12));
  CHECK_THAT(f.wake.max_us, WithinAbs(3000, 1e-12));
  CHECK_THAT(f.wake.p50_us, WithinAbs(40, 1e-12));  // nearest rank: 4th of 8 sorted
}

TEST_CASE("no wakes: zero fractions, no division by zero", "[bench]") {
  const auto f = summarizeLateness({}, 1000);
  CHECK(f.wakes == 0);
  CHECK(f.late == 0);
  CHECK(f.late_fraction == 0.0);
}

TEST_CASE("the probe runs one pinned thread per CPU asked for, each records, and finish stops them",
          "[bench]") {
  TimerProbe probe(std::chrono::milliseconds(1), 1, 1.0, hexapod::dds::allowedCpus());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto f = probe.finish();
  CHECK(f.threads == static_cast<int>(hexapod::dds::allowedCpus().size()));
  CHECK(f.pinned);
  // Every thread records at least its first wake, however late it ran (no timing assumed).
  CHECK(f.wakes >= static_cast<std::uint64_t>(f.threads));
  CHECK(f.late <= f.wakes);
  CHECK(f.wake.p50_us >= 0.0);       // absolute deadlines: never woken early
  CHECK(probe.finish().wakes == 0);  // a second finish has nothing left
}

namespace {
TimerFloor floorWith(std::uint64_t wakes, std::uint64_t late, double p99_us) {
  TimerFloor f;
  f.wakes = wakes;
  f.late = late;
  f.late_fraction = static_cast<double>(late) / static_cast<double>(wakes);
  f.wake.p99_us = p99_us;
  return f;
}
}  // namespace

TEST_CASE("a floor holds 1 kHz up to 2 % missed periods and a p99 wake of half a period") {
  CHECK_FALSE(
      rateProblem(floorWith(1000, 20, 500), 1000).has_value());        // both exactly at the limit
  CHECK_FALSE(rateProblem(floorWith(2000, 5, 80), 1000).has_value());  // this VM on a good day
}

TEST_CASE("a floor that misses periods gets one sentence with the figure") {
  const auto why = rateProblem(floorWith(2000, 480, 1500), 1000);  // the 24 %
  REQUIRE(why.has_value());
  CHECK_THAT(*why, Catch::Matchers::Contains("24.0 %") && Catch::Matchers::Contains("1 ms"));
  CHECK_THAT(*why, Catch::Matchers::Contains("under 2 %"));
}

TEST_CASE("a floor with few missed periods but a late p99 does not hold the rate either") {
  const auto why = rateProblem(floorWith(2000, 10, 700), 1000);
  REQUIRE(why.has_value());
  CHECK_THAT(*why,
             Catch::Matchers::Contains("700 us") && Catch::Matchers::Contains("under 500 us"));
}

TEST_CASE("no wakes recorded: the rate is not taken as held") {
  TimerFloor none;
  CHECK(rateProblem(none, 1000).has_value());
}

TEST_CASE("limits are the caller's: a stricter late fraction refuses what the default accepts") {
  CHECK(rateProblem(floorWith(1000, 5, 100), 1000, {0.001, 0.5}).has_value());
  CHECK_FALSE(rateProblem(floorWith(1000, 5, 100), 1000).has_value());
}

TEST_CASE("priority 0 probes at normal scheduling and says so") {
  TimerProbe probe(std::chrono::milliseconds(1), 0, 1.0, {});
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto f = probe.finish();
  CHECK(f.threads == 1);
  CHECK_FALSE(f.realtime);
  CHECK(f.wakes >= 1);
}
