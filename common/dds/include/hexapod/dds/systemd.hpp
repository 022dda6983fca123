#pragma once
// The systemd notification protocol (sd_notify, libsystemd) for the services' Type=notify
// units: READY=1 once the config is validated and the DDS entities exist, WATCHDOG=1 from the
// health loop while the service's loop makes progress, STATUS= with the Health text, STOPPING=1
// on shutdown. Every call is a no-op when NOTIFY_SOCKET is unset (not started by systemd).
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace hexapod::dds::systemd {

/// True when the process was started with a notification socket (NOTIFY_SOCKET set).
bool enabled() noexcept;

/// Sends `assignments` ("READY=1\nSTATUS=...") to the notification socket; false when there
/// is none or sending failed (a service carries on either way: systemd is not its loop).
bool notify(const std::string& assignments) noexcept;

bool ready() noexcept;                        ///< READY=1
bool stopping() noexcept;                     ///< STOPPING=1
bool watchdog() noexcept;                     ///< WATCHDOG=1
bool status(std::string_view text) noexcept;  ///< STATUS=<text> (one line: newlines replaced)

/// WATCHDOG_USEC for this process (sd_watchdog_enabled), zero when systemd asked for none.
std::chrono::microseconds watchdogInterval() noexcept;

/// The STATUS= line of a Health state: "ENABLED" or "FAULT: actuator fault" (at most 160
/// characters of text, newlines replaced by blanks).
std::string statusText(std::string_view state, std::string_view text);

/// Whether the health loop may ping the watchdog. A service that reports progress (its loop
/// thread calls ServiceHealth::alive() every wake) is pinged for only when that counter moved
/// since the last ping: a loop stuck in a cycle (or behind a lock) stops the pings and systemd
/// restarts the process. A service that never reports progress is pinged for while its health
/// thread runs.
class WatchdogGate {
 public:
  /// `progress`: the alive() counter now (0: the service never reported any).
  bool due(std::uint64_t progress) noexcept {
    if (progress == 0) return true;
    if (progress == last_) return false;
    last_ = progress;
    return true;
  }

 private:
  std::uint64_t last_ = 0;
};

}  // namespace hexapod::dds::systemd
