#pragma once
// hexapodctl's command line, parsed without DDS (unit-tested in tests/unit/hexapodctl): CLI11
// through hexapod::cli for the subcommands and options, and the axis grammar of move / limits /
// pivot (`move x=10mm rz=0.1deg`) for their positional arguments.
#include "hexapod/cli/app.hpp"

#include <hexapod/idl/Sim.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::ctl {

/// Exit codes (documented in the --help footer and the README). Usage = 2 as in every tool.
enum ExitCode : int {
  kExitCompleted = 0,
  kExitRejected = 1,
  kExitUsage = cli::kExitUsage,  ///< arguments, track file
  kExitTimedOut = 3,             ///< no acknowledgement, no planner, no status
  kExitDds = 4,                  ///< DDS / QoS profile setup
  kExitFailed = 5,               ///< stopped, aborted, fault
  kExitInterrupted = 130,        ///< Ctrl-C while waiting (the command goes on)
};

/// A usage mistake in a positional argument (bad token, missing unit): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Verb {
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
  Clear,
  Fault,
  Telescope,    ///< telescope play FILE: publish TelescopeState (a TCS simulator)
  Compensation  ///< compensation on|off
};
const char* toString(Verb v);

/// A simulator fault to inject (`hexapodctl fault ...`), as SimFault carries it: channel 0..5 on
/// the topic (1..6 on the command line), 6 with FAULT_NONE for every channel; value SI (m, m/s, N)
/// or a gain 0..1, see idl/Sim.idl.
struct FaultSpec {
  msg::SimFaultKind kind = msg::FAULT_NONE;
  unsigned channel = 0;
  double value = 0;
};

/// SET_LIMITS values, SI; 0 keeps the active value (as the IDL defines).
struct LimitValues {
  double velocity = 0, acceleration = 0, jerk = 0;              ///< m/s, m/s^2, m/s^3
  double rot_velocity = 0, rot_acceleration = 0, rot_jerk = 0;  ///< rad/s, rad/s^2, rad/s^3
  std::array<double, 3> workspace = {0, 0, 0};                  ///< m, half range per axis
  double workspace_rotation = 0;                                ///< rad
};

struct Options {
  Verb verb = Verb::Status;
  int domain = -1;
  std::string profile;   ///< empty: deploy/qos/single_host.xml
  std::string security;  ///< DDS-Security identity directory; empty: $HEXAPOD_SECURITY, else plain
  /// The identity in it (tcs, operator; injector for `fault`); empty: operator, or injector for
  /// `fault` (defaultIdentity).
  std::string identity;
  double timeout_s = 60;  ///< s, for the final acknowledgement (status: the first sample, 5)
  std::string sender;     ///< empty: hexapodctl@host:pid
  bool no_wait = false;   ///< return after the first acknowledgement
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
  double lead_s = 0.2;  ///< s, each sample is sent this long before its time
  // fault
  FaultSpec fault;
  // telescope play
  std::string telescope_file;
  double telescope_rate_hz = 20;     ///< Hz, TelescopeState samples
  bool telescope_hold = false;       ///< after the last keyframe, go on publishing it until Ctrl-C
  bool telescope_sim_clock = false;  ///< --clock sim: keyframe times are the simulator's
  // compensation
  bool compensation_on = false;
};

/// Parses the words after `fault` (`sensor jump 3 5um`, `clear all`); throws UsageError naming
/// the word that is wrong and what is accepted.
FaultSpec parseFault(const std::vector<std::string>& words);
/// The accepted words, for --help and messages.
const char* faultUsage();
/// "sensor jump channel 3: 5 um", for messages (channels 1..6).
std::string faultText(const FaultSpec& f);

/// Parses the arguments after the program name into `o`; `env_domain`: $HEXAPOD_DOMAIN or
/// null. nullopt: go on. Otherwise the exit code to return: 0 after --help / --version (on
/// s.out), kExitUsage after a usage error (on s.err, naming the token or option, the closest
/// valid one, and what is accepted).
std::optional<int> parseArgs(const std::vector<std::string>& args, const char* env_domain,
                             Options& o, cli::Streams s = {});

/// "hexapodctl@host:pid" cut to the IDL's 32 characters (the host part shortened).
std::string defaultSender(const std::string& host, long pid);

}  // namespace hexapod::ctl
