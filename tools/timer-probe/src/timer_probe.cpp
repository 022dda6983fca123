#include "hexapod/probe/timer_probe.hpp"

#include "hexapod/dds/clock.hpp"
#include "hexapod/dds/cpu.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>

#include <fmt/format.h>

namespace hexapod::probe {

namespace {
std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}
}  // namespace

TimerProbe::TimerProbe(std::chrono::nanoseconds period, int priority, double expected_seconds,
                       std::vector<int> cpus)
    : period_(period),
      priority_(priority),
      reserve_(static_cast<std::size_t>(std::max(1.0, expected_seconds) * 1e9 /
                                        static_cast<double>(period.count())) +
               1024) {
  if (cpus.empty()) cpus.push_back(-1);  // affinity unknown: one unpinned lane
  for (int c : cpus) {
    auto lane = std::make_unique<Lane>();
    lane->cpu = c;
    lane->lateness_us.reserve(reserve_);
    lanes_.push_back(std::move(lane));
  }
  try {
    for (auto& lane : lanes_) lane->thread = std::thread([this, l = lane.get()] { run(*l); });
  } catch (...) {
    finish();  // joins the threads already started
    throw;
  }
}

TimerProbe::~TimerProbe() {
  if (!finished_) finish();
}

void TimerProbe::run(Lane& lane) {
  if (lane.cpu >= 0) lane.pinned = dds::pinCallingThread({lane.cpu});
  lane.realtime = priority_ > 0 && dds::PeriodicClock::tryRealtimePriority(priority_);
  // Deadlines advance by whole periods whatever happened: after a stall of n periods the
  // wakes that follow come n-1, n-2, ... periods late, so every missed period is counted.
  // At least one wake is recorded, however late the thread first ran.
  std::int64_t deadline = monoNs() + period_.count();
  do {
    const timespec ts = toTimespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t late = monoNs() - deadline;
    if (lane.reset.exchange(false)) lane.lateness_us.clear();
    if (lane.lateness_us.size() < reserve_)
      lane.lateness_us.push_back(static_cast<double>(late) * 1e-3);
    deadline += period_.count();
  } while (!stop_.load(std::memory_order_relaxed));
}

void TimerProbe::reset() {
  for (auto& lane : lanes_) lane->reset = true;
}

TimerFloor summarizeLateness(std::vector<double> lateness_us, double period_us) {
  TimerFloor f;
  f.wakes = lateness_us.size();
  f.late = static_cast<std::uint64_t>(std::count_if(lateness_us.begin(), lateness_us.end(),
                                                    [&](double us) { return us > period_us; }));
  f.late_fraction = f.wakes ? static_cast<double>(f.late) / static_cast<double>(f.wakes) : 0.0;
  f.wake = dds::summarize(std::move(lateness_us));
  return f;
}

std::optional<std::string> rateProblem(const TimerFloor& f, double period_us,
                                       const RateLimits& limits) {
  const double hz = period_us > 0 ? 1e6 / period_us : 0.0;
  if (f.wakes == 0)
    return fmt::format(
        "the timer probe recorded no wake, so this machine's floor at {:.0f} Hz is unknown", hz);
  if (f.late_fraction > limits.max_late_fraction)
    return fmt::format(
        "this machine missed {:.1f} % of {:.0f} ms timer periods in {} wakes (the {:.0f} Hz loop "
        "needs under {:.0f} %)",
        100 * f.late_fraction, 1e-3 * period_us, f.wakes, hz, 100 * limits.max_late_fraction);
  if (f.wake.p99_us > limits.max_p99_fraction_of_period * period_us)
    return fmt::format(
        "this machine's timer wakes were {:.0f} us late at p99 (the {:.0f} Hz loop needs under "
        "{:.0f} us)",
        f.wake.p99_us, hz, limits.max_p99_fraction_of_period * period_us);
  return std::nullopt;
}

TimerFloor TimerProbe::finish() {
  if (finished_) return {};
  finished_ = true;
  stop_ = true;
  std::vector<double> all;
  const double period_us = static_cast<double>(period_.count()) * 1e-3;
  std::vector<std::pair<int, double>> by_cpu;
  bool realtime = true, pinned = true;
  for (auto& lane : lanes_) {
    if (lane->thread.joinable()) lane->thread.join();
    by_cpu.emplace_back(lane->cpu, summarizeLateness(lane->lateness_us, period_us).late_fraction);
    all.insert(all.end(), lane->lateness_us.begin(), lane->lateness_us.end());
    realtime = realtime && lane->realtime;
    pinned = pinned && lane->pinned;
  }
  TimerFloor f = summarizeLateness(std::move(all), period_us);
  f.late_fraction_by_cpu = std::move(by_cpu);
  f.realtime = realtime;
  f.pinned = pinned;
  f.threads = static_cast<int>(lanes_.size());
  return f;
}

}  // namespace hexapod::probe
