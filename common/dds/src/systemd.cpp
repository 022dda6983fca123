#include "hexapod/dds/systemd.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace hexapod::dds::systemd {

bool enabled() noexcept {
  const char* s = std::getenv("NOTIFY_SOCKET");
  return s != nullptr && *s != '\0';
}

bool notify(const std::string& assignments) noexcept {
  if (!enabled()) return false;
  // unset_environment 0: every later notification (watchdog, status) needs the socket too.
  return sd_notify(0, assignments.c_str()) > 0;
}

bool ready() noexcept { return notify("READY=1"); }
bool stopping() noexcept { return notify("STOPPING=1"); }
bool watchdog() noexcept { return notify("WATCHDOG=1"); }

bool status(std::string_view text) noexcept {
  if (!enabled()) return false;
  try {
    std::string line = "STATUS=";
    for (char c : text) line += (c == '\n' || c == '\r') ? ' ' : c;
    return notify(line);
  } catch (...) {  // allocation: the status is best effort
    return false;
  }
}

std::chrono::microseconds watchdogInterval() noexcept {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return std::chrono::microseconds{0};
  return std::chrono::microseconds{static_cast<long long>(usec)};
}

std::string statusText(std::string_view state, std::string_view text) {
  std::string s(state);
  if (!text.empty()) {
    s += ": ";
    for (char c : text.substr(0, 160)) s += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return s;
}

}  // namespace hexapod::dds::systemd
