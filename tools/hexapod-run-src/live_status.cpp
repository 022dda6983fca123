#include "live_status.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace hexapod::run {

const char* toWords(HexapodState s) noexcept {
  switch (s) {
    case HexapodState::Disabled:
      return "DISABLED";
    case HexapodState::Idle:
      return "IDLE";
    case HexapodState::Moving:
      return "MOVING";
    case HexapodState::Tracking:
      return "TRACKING";
    case HexapodState::Stopping:
      return "STOPPING";
    case HexapodState::Fault:
      return "FAULT";
    case HexapodState::Unknown:
      break;
  }
  return "no status";
}

const char* toWords(ServiceState s) noexcept {
  switch (s) {
    case ServiceState::Starting:
      return "starting";
    case ServiceState::Standby:
      return "standby";
    case ServiceState::Disabled:
      return "disabled";
    case ServiceState::Enabled:
      return "enabled";
    case ServiceState::Fault:
      return "FAULT";
    case ServiceState::Stopping:
      return "stopping";
    case ServiceState::Unknown:
      break;
  }
  return "no heartbeat";
}

std::string servicesInWords(const std::vector<ServiceView>& services) {
  if (services.empty()) return "none";
  std::map<ServiceState, int> count;
  for (const auto& s : services) ++count[s.state];
  // The most common state names the group; ties go to the first service's state, so the text
  // does not flip between equal groups from one line to the next.
  ServiceState common = services.front().state;
  for (const auto& [state, n] : count)
    if (n > count[common]) common = state;
  if (count[common] == static_cast<int>(services.size()))
    return fmt::format("all {} {}", services.size(), toWords(common));
  std::string out = fmt::format("{} {}", count[common], toWords(common));
  for (const auto& s : services)
    if (s.state != common) out += fmt::format(", {} {}", s.name, toWords(s.state));
  return out;
}

std::string formatLive(const LiveStatus& s) {
  std::string err = s.error_um && s.error_urad
                        ? fmt::format("err {:.3f} um {:.3f} urad", *s.error_um, *s.error_urad)
                        : std::string("err n/a");
  return fmt::format(
      "{:>6.1f}s {} | hexapod {} | services {} | {} | {:.0f} Hz | latency p50 {:.0f} us p99 "
      "{:.0f} us | actuators {}",
      s.elapsed_s, s.step, toWords(s.hexapod), servicesInWords(s.services), err, s.loop_rate_hz,
      s.latency_p50_us, s.latency_p99_us, s.actuators_in_force ? "force" : "braked");
}

std::string LiveWriter::update(double now_s, std::string_view stamp, std::string_view line) {
  if (terminal_) {
    // Pad over a longer previous line instead of clearing it (no terminal control codes).
    std::string out = "\r";
    out.append(line);
    if (last_width_ > line.size()) out.append(last_width_ - line.size(), ' ');
    last_width_ = line.size();
    open_line_ = true;
    return out;
  }
  if (last_s_ && now_s - *last_s_ < min_interval_s_) return {};
  last_s_ = now_s;
  return fmt::format("{} {}\n", stamp, line);
}

std::string LiveWriter::finish() {
  if (!open_line_) return {};
  open_line_ = false;
  last_width_ = 0;
  return "\n";
}

std::string outcomeLine(const Outcome& o) {
  const std::string failed =
      o.failed_step.empty() ? std::string("FAILED") : "FAILED at " + o.failed_step;
  switch (o.mode) {
    case RunMode::Demo:
      return fmt::format("  demo:                {}", o.interrupted ? "interrupted"
                                                      : o.ok        ? "completed"
                                                                    : failed);
    case RunMode::Hold:
      if (!o.ok) return fmt::format("  hold:                {}; no demo (--hold)", failed);
      return fmt::format("  hold:                {} {:.1f} s; no demo (--hold)",
                         o.interrupted ? "interrupted after" : "held", o.held_s);
    case RunMode::NoDemo:
      return fmt::format("  start:               {}; no demo (--no-demo)",
                         o.interrupted ? "interrupted"
                         : o.ok        ? "every service up, the hexapod enabled"
                                       : failed);
  }
  return {};
}

}  // namespace hexapod::run
