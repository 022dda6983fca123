#pragma once
// hexapodctl's command line, parsed without DDS (unit-tested in tests/unit/hexapodctl).
#include "units.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::ctl {

/// Exit codes (documented in usage() and the README).
enum ExitCode : int {
  kExitCompleted = 0,
  kExitRejected = 1,
  kExitFailed = 2,
  kExitTimedOut = 3,  ///< no acknowledgement, no planner, no status
  kExitDds = 4,       ///< DDS / QoS profile setup
  kExitUsage = 64,
};

enum class Verb {
  Help,
  Status,
  Enable,
  Disable,
  Move,
  Home,
  Pivot,
  Limits,
  Track,
  Stop,
  Abort,
  Clear
};
const char* toString(Verb v);

/// SET_LIMITS values, SI; 0 keeps the active value (as the IDL defines).
struct LimitValues {
  double velocity = 0, acceleration = 0, jerk = 0;              ///< m/s, m/s^2, m/s^3
  double rot_velocity = 0, rot_acceleration = 0, rot_jerk = 0;  ///< rad/s, rad/s^2, rad/s^3
  std::array<double, 3> workspace = {0, 0, 0};                  ///< m, half range per axis
  double workspace_rotation = 0;                                ///< rad
};

struct Options {
  Verb verb = Verb::Help;
  int domain = -1;
  std::string profile;    ///< empty: deploy/qos/single_host.xml
  double timeout_s = 60;  ///< for the final acknowledgement (status: for the first sample)
  bool timeout_given = false;
  std::string sender;    ///< empty: hexapodctl@host:pid
  bool no_wait = false;  ///< return after the first acknowledgement
  bool watch = false, json = false;
  std::optional<int> count;           ///< status --watch: stop after N samples
  std::optional<double> valid_for_s;  ///< deadline: valid_until = send time + this
  // move
  bool relative = false;
  std::array<double, 3> translation = {0, 0, 0};  ///< m
  std::array<double, 3> rotation = {0, 0, 0};     ///< rad, rx ry rz (fixed axes, R = Rz Ry Rx)
  // pivot
  std::array<double, 3> pivot = {0, 0, 0};  ///< m, platform frame
  LimitValues limits;
  // track
  std::string track_file;
  double lead_s = 0.2;  ///< each sample is sent this long before its time
  bool lead_given = false;
};

/// Parses the arguments after the program name. `env_domain`: $HEXAPOD_DOMAIN or null.
/// Throws UsageError naming the offending token.
Options parseArgs(const std::vector<std::string>& args, const char* env_domain = nullptr);

/// The --help text.
std::string usage();

/// "hexapodctl@host:pid" cut to the IDL's 32 characters (the host part shortened).
std::string defaultSender(const std::string& host, long pid);

}  // namespace hexapod::ctl
