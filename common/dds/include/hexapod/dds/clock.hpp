#pragma once
// The two clocks of the system (docs/architecture.md, "Clocks"): real time (a 1 kHz wall-clock
// tick) and lockstep (the simulator steps when the command for the previous step arrived; the other
// services follow the sensor samples). Services that own a periodic loop use PeriodicClock in real
// time.
#include <chrono>
#include <cstdint>
#include <string>

namespace hexapod::dds {

enum class ClockMode { RealTime, Lockstep };
/// "realtime" / "lockstep"; throws std::invalid_argument otherwise.
ClockMode parseClockMode(const std::string& s);
const char* toString(ClockMode m) noexcept;

/// A fixed-rate tick on the monotonic clock. wait() sleeps until the next tick; when the
/// caller was late by more than one period it skips the missed ticks and counts an overrun.
class PeriodicClock {
 public:
  explicit PeriodicClock(std::chrono::nanoseconds period);
  /// Sleeps until the next tick; false when the tick was already past (overrun).
  bool wait();
  std::chrono::nanoseconds period() const { return period_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t overruns() const { return overruns_; }
  /// Tries to raise the calling thread to SCHED_FIFO `priority` (needs privileges); false if
  /// refused. Real deployments run the loop threads with real-time priority.
  static bool tryRealtimePriority(int priority);

 private:
  std::chrono::nanoseconds period_;
  std::chrono::steady_clock::time_point next_;
  std::uint64_t ticks_ = 0, overruns_ = 0;
};

}  // namespace hexapod::dds
