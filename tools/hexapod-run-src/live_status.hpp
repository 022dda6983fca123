#pragma once
// hexapod-run's text without DDS (tests/unit/run tests it): the live status line, how it is
// written (one rewritten line on a terminal, timestamped plain lines at most once a second
// otherwise, so a redirected log holds no `\r`), and the summary's outcome line.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hexapod::run {

/// The hexapod's state as the planner reports it (HexapodStatus.state), plus "none yet".
enum class HexapodState { Unknown, Disabled, Idle, Moving, Tracking, Stopping, Fault };
/// A service's lifecycle state (Health.state), plus "no heartbeat yet".
enum class ServiceState { Unknown, Starting, Standby, Disabled, Enabled, Fault, Stopping };

/// "DISABLED", "IDLE", "MOVING", "TRACKING", "STOPPING", "FAULT", "no status".
const char* toWords(HexapodState s) noexcept;
/// "starting", "standby", "disabled", "enabled", "FAULT", "stopping", "no heartbeat".
const char* toWords(ServiceState s) noexcept;

struct ServiceView {
  std::string name;  ///< short name for people: "sim", "encoder", "estimator", ...
  ServiceState state = ServiceState::Unknown;
};

/// The services in words, shortest first: "all 6 enabled" when they agree, else the most
/// common state and the exceptions, e.g. "5 enabled, controller FAULT".
std::string servicesInWords(const std::vector<ServiceView>& services);

struct LiveStatus {
  double elapsed_s = 0;
  std::string step;  ///< what hexapod-run is doing: "move +x 20mm", "holding", ...
  HexapodState hexapod = HexapodState::Unknown;
  std::vector<ServiceView> services;
  std::optional<double> error_um, error_urad;  ///< simulator truth vs setpoint
  double loop_rate_hz = 0, latency_p50_us = 0, latency_p99_us = 0;
  bool actuators_in_force = false;  ///< false: brakes on
};

/// One line, no line break: "  12.3s move +x 20mm | hexapod MOVING | services all 6 enabled |
/// err 1.234 um 0.567 urad | 1000 Hz | latency p50 120 us p99 300 us | actuators force".
std::string formatLive(const LiveStatus& s);

/// Writes the live line: on a terminal it rewrites one line (`\r`, padded over the previous
/// text); elsewhere it emits a plain timestamped line at most once per `min_interval_s`.
class LiveWriter {
 public:
  explicit LiveWriter(bool terminal, double min_interval_s = 1.0)
      : terminal_(terminal), min_interval_s_(min_interval_s) {}
  /// The text to write for `line` at time `now_s` (a monotonic clock); empty: nothing now.
  /// `stamp` prefixes a non-terminal line (the wall time, e.g. "2026-12-19T18:40:01.250").
  std::string update(double now_s, std::string_view stamp, std::string_view line);
  /// What ends the live output before other text: a line break on a terminal after a live
  /// line, else nothing.
  std::string finish();
  bool terminal() const { return terminal_; }

 private:
  bool terminal_;
  double min_interval_s_;
  std::optional<double> last_s_;
  std::size_t last_width_ = 0;
  bool open_line_ = false;
};

/// What the run did, for the summary's first line.
enum class RunMode { Demo, Hold, NoDemo };
struct Outcome {
  RunMode mode = RunMode::Demo;
  bool ok = false;           ///< every step completed
  bool interrupted = false;  ///< Ctrl-C / SIGTERM
  double held_s = 0;         ///< hold: how long it held
  std::string failed_step;   ///< the step that failed, if any
};
/// E.g. "demo:                completed", "hold:                held 10.0 s; no demo (--hold)",
/// "start:               enabled, no demo (--no-demo)".
std::string outcomeLine(const Outcome& o);

}  // namespace hexapod::run
