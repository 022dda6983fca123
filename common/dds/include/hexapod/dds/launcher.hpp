#pragma once
// Starting the system as separate processes (hexapod-run, hexapod-bench realtime, the
// integration tests). Only PIDs started here are ever signalled.
#include "hexapod/dds/clock.hpp"

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace hexapod::dds {

/// Directory of the running executable (build/bin for every binary of this project).
std::string executableDir();
/// $HEXAPOD_DEPLOY_DIR when set, else /etc/hexapod when installed from the package (services
/// in <bin>/../libexec/hexapod; <bin>/../../etc/hexapod), else the source tree's deploy/.
std::string defaultDeployDir();
/// Where the services' executables are: <bin>/../libexec/hexapod when installed, else
/// executableDir() (build/bin).
std::string serviceDir();

struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int status = 0;  ///< waitpid status once it has exited
};

/// A set of child processes. Each child gets its own process group (Ctrl-C in the terminal
/// reaches only the launcher, which then stops them in order), SIGTERM if the launcher dies
/// (PR_SET_PDEATHSIG), SIGINT/SIGTERM unblocked, stdout+stderr to `output_file`.
class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();  ///< stopAll()
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// Starts argv[0] (a path). Throws std::runtime_error if fork/exec fails or a child of that
  /// name is running. A child of that name that has exited is replaced (a restart), and its
  /// output file is appended to instead of truncated.
  pid_t spawn(const std::string& name, const std::vector<std::string>& argv,
              const std::string& output_file);
  /// Reaps exited children; returns the names of those that exited since the last call.
  std::vector<std::string> poll();
  bool running(const std::string& name);
  /// Sends `sig` to the named child (if running).
  bool signal(const std::string& name, int sig);
  /// Waits for the named child to exit; returns its exit code (128+signal when killed), or -1
  /// on timeout.
  int wait(const std::string& name, std::chrono::milliseconds timeout);
  /// SIGTERM to every running child in reverse start order, SIGKILL after `grace`.
  void stopAll(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  const std::vector<Child>& children() const { return children_; }
  /// Exit code (or 128+signal) of an exited child, -1 if still running / unknown.
  int exitCode(const std::string& name) const;

 private:
  Child* find(const std::string& name);
  std::vector<Child> children_;
};

/// The whole control system on this host.
struct SystemOptions {
  std::string bin_dir;       ///< empty: serviceDir()
  std::string deploy_dir;    ///< empty: defaultDeployDir()
  int domain_id = -1;        ///< required
  std::string profile_file;  ///< empty: <deploy>/qos/single_host.xml
  ClockMode clock = ClockMode::RealTime;
  std::string log_dir;  ///< required: service logs and outputs
  std::string log_level = "info";
  /// Services in start order; config <deploy>/services/<name>.pbtxt unless overridden below.
  std::vector<std::string> services = {"hexapod_sim",     "actuator_io", "controller",
                                       "state_estimator", "encoder_io",  "trajectory_planner"};
  /// The configs' CPU plan (common.cpus, idle_poll). false: every service gets --cpus any,
  /// e.g. where several systems share the machine, as the integration tests do.
  bool cpu_plan = true;
  /// Optional per-service config overrides: {"controller", "/path/to/bad.pbtxt"}.
  std::vector<std::pair<std::string, std::string>> configs;
  /// DDS-Security: every service gets `--security DIR` (its identity: its own name in DIR,
  /// tools/hexapod-pki layout). Empty: the configs' common.security_dir (the deployed configs
  /// leave it empty: plain DDS, each service warns).
  std::string security_dir;
  /// Extra arguments per service: {"trajectory_planner", "--commanders"}, {..., "tcs"}.
  std::vector<std::pair<std::string, std::string>> extra_args;
};

/// The config file a service gets from these options.
std::string serviceConfig(const SystemOptions& o, const std::string& service);
/// The command line a service gets from these options.
std::vector<std::string> serviceCommand(const SystemOptions& o, const std::string& service);
/// Starts every service of `o` in `group`.
void startSystem(ProcessGroup& group, const SystemOptions& o);

/// tools/hexapod-pki: next to this executable (the package's /usr/bin), else the source tree's.
std::string pkiTool();
/// Every identity tools/hexapod-pki knows: the services, the roles tcs, operator, engineering and
/// the fault injectors' injector.
const std::vector<std::string>& pkiIdentities();
/// Throw-away DDS-Security identities for one run: a new site CA pair in `dir` (created mode
/// 0700; keys 0600 as the tool makes them), one identity per name, the deployed governance and
/// permissions (<deploy>/security) signed. Output of the tool in dir/hexapod-pki.log. Throws
/// std::runtime_error naming that log when the tool fails. Takes ~0.3 s per identity.
void makeThrowawayPki(const std::string& dir, const std::vector<std::string>& names);
/// Runs argv (argv[0] a path) with stdout+stderr appended to `output_file`; its exit code
/// (128 + signal when killed, -1 when it cannot start).
int runTool(const std::vector<std::string>& argv, const std::string& output_file);

}  // namespace hexapod::dds
