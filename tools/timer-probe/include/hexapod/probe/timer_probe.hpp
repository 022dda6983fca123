#pragma once
// The machine's own scheduling floor, measured in the same run as the loop: one thread per CPU,
// pinned, SCHED_FIFO above the loop, wakes on an absolute 1 kHz deadline and records how late
// it woke (like cyclictest). A loop cycle needs several such wakes in a row, so when a bare
// timer wake misses a whole period more often than the loop's goal allows, the host (not the
// loop) sets the limit. The probe costs two short wakes per ms.
// Used by hexapod-bench realtime (the floor next to the loop's figures) and by hexapod-run
// (whether this machine can run the demo in real time at all: holdsRate()).
#include "hexapod/dds/monitor.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace hexapod::probe {

struct TimerFloor {
  dds::LatencySummary wake;  ///< wake-up lateness after the deadline, us
  std::uint64_t wakes = 0;
  std::uint64_t late = 0;  ///< wakes more than one period after their deadline (missed periods)
  double late_fraction = 0;
  int threads = 0;  ///< probe threads: one per CPU asked for
  bool realtime =
      false;  ///< every thread got SCHED_FIFO (else the figures include normal scheduling)
  bool pinned = false;  ///< every thread is pinned to its CPU
  /// Per probe thread: its CPU (-1: unpinned) and its late fraction. An idle-polled CPU (the
  /// loop's, ServiceCommon.idle_poll) has a far lower floor than one that halts.
  std::vector<std::pair<int, double>> late_fraction_by_cpu;
};

/// Summarises wake lateness samples (us): a wake more than `period_us` late missed a period.
TimerFloor summarizeLateness(std::vector<double> lateness_us, double period_us);

/// The limits above which a machine is taken not to hold a control rate (period `period_us`).
/// A loop cycle is about four timer wakes in a row (simulator or encoder read, estimator,
/// controller, actuator output), so a fraction f of late wakes makes up to ~4f of the cycles
/// late, and a 4 ms gap (the controller's state timeout) brakes the loop. At 2 % missed periods
/// that is up to ~8 % late cycles: the demo's moves show excursions and the sensor rate check
/// trips (issue 11: 24 % missed gave 400-520 Hz and a RateExceeded fault), while this VM's
/// ordinary floor, 0.15-0.66 % over a day (docs/benchmarks.md), completes it. A machine near
/// the limit runs the demo in lockstep, which is the safe side. A p99 wake beyond half a period
/// leaves less than half the period for the four hops of the 1 % of cycles that meet one.
struct RateLimits {
  double max_late_fraction = 0.02;
  double max_p99_fraction_of_period = 0.5;
};

/// nullopt when `f` (measured with period `period_us`) holds the rate; otherwise one plain
/// sentence saying what this machine missed, with the figure. A floor without wakes holds
/// nothing.
std::optional<std::string> rateProblem(const TimerFloor& f, double period_us,
                                       const RateLimits& limits = {});

class TimerProbe {
 public:
  /// Starts one probe thread per CPU of `cpus` now (empty: one unpinned thread); priority:
  /// SCHED_FIFO priority (1..99), or 0 for normal scheduling (what a SCHED_OTHER process sees).
  TimerProbe(std::chrono::nanoseconds period, int priority, double expected_seconds,
             std::vector<int> cpus);
  ~TimerProbe();
  TimerProbe(const TimerProbe&) = delete;
  TimerProbe& operator=(const TimerProbe&) = delete;

  /// Forgets what was recorded so far (call at the start of the measuring window).
  void reset();
  /// Stops the threads and summarises the window.
  TimerFloor finish();

 private:
  struct Lane {
    int cpu = 0;
    std::atomic<bool> realtime{false};
    std::atomic<bool> pinned{false};
    std::atomic<bool> reset{false};
    std::vector<double> lateness_us;
    std::thread thread;
  };
  void run(Lane& lane);

  std::chrono::nanoseconds period_;
  int priority_;
  std::size_t reserve_;
  std::atomic<bool> stop_{false};
  std::vector<std::unique_ptr<Lane>> lanes_;
  bool finished_ = false;
};

}  // namespace hexapod::probe
