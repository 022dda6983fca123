// The realtime benchmark's machine-floor probe: how it counts missed periods, and that the
// threads record and stop. Nothing here asserts on how late this machine is.
#include "timer_probe.hpp"

#include "hexapod/dds/cpu.hpp"

#include <catch2/catch.hpp>

#include <thread>

using hexapod::bench::summarizeLateness;
using hexapod::bench::TimerProbe;
using Catch::Matchers::WithinAbs;

TEST_CASE("a wake later than one period counts as a missed period, one exactly a period late does not", "[bench]") {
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

TEST_CASE("the probe runs one pinned thread per CPU asked for, each records, and finish stops them", "[bench]") {
  TimerProbe probe(std::chrono::milliseconds(1), 1, 1.0, hexapod::dds::allowedCpus());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto f = probe.finish();
  CHECK(f.threads == static_cast<int>(hexapod::dds::allowedCpus().size()));
  CHECK(f.pinned);
  // Every thread records at least its first wake, however late it ran (no timing assumed).
  CHECK(f.wakes >= static_cast<std::uint64_t>(f.threads));
  CHECK(f.late <= f.wakes);
  CHECK(f.wake.p50_us >= 0.0);  // absolute deadlines: never woken early
  CHECK(probe.finish().wakes == 0);  // a second finish has nothing left
}
