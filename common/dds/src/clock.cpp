#include "hexapod/dds/clock.hpp"

#include <pthread.h>
#include <sched.h>

#include <stdexcept>
#include <thread>

namespace hexapod::dds {

ClockMode parseClockMode(const std::string& s) {
  if (s == "realtime" || s.empty()) return ClockMode::RealTime;
  if (s == "lockstep") return ClockMode::Lockstep;
  throw std::invalid_argument("clock must be \"realtime\" or \"lockstep\", not \"" + s + "\"");
}

const char* toString(ClockMode m) noexcept {
  return m == ClockMode::Lockstep ? "lockstep" : "realtime";
}

PeriodicClock::PeriodicClock(std::chrono::nanoseconds period)
    : period_(period), next_(std::chrono::steady_clock::now() + period) {}

bool PeriodicClock::wait() {
  const auto now = std::chrono::steady_clock::now();
  bool in_time = true;
  if (now > next_ + period_) {
    // Late by more than a period: skip the missed ticks instead of bursting to catch up.
    ++overruns_;
    in_time = false;
    const auto missed = (now - next_) / period_;
    next_ += missed * period_;
  }
  std::this_thread::sleep_until(next_);
  next_ += period_;
  ++ticks_;
  return in_time;
}

bool PeriodicClock::tryRealtimePriority(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}

}  // namespace hexapod::dds
