#pragma once
// hexapod-run's command line (hexapod::cli: --help, --version, exit 2 naming the option).
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::run {

struct Options {
  int domain = -1;
  std::string log_dir, profile, clock = "auto", log_level = "info";
  double hold_s = 0;
  /// --console-port: hexapod-console's port (0: no console); its URL, with the session token,
  /// goes to <log-dir>/console.url.
  int console_port = 8080;
  bool cpu_plan = true;
  bool demo = true;   ///< false: --no-demo (start, enable, report, stop)
  bool hold = false;  ///< --hold given: no demo, hold hold_s
  /// --site FILE --host NAME: that host's share of the site, supervised (site_run.hpp).
  std::string site, host;
  /// --rt-priority SERVICE=N (site mode): the service's SCHED_FIFO priority instead of its
  /// config's.
  std::vector<std::pair<std::string, int>> rt_priorities;
  /// --secure: DDS-Security with throw-away identities made for this run (security_run.hpp);
  /// without it (and without a secure site) plain DDS, with a warning.
  bool secure = false;
};

/// nullopt: run with `o`; otherwise the exit code (0 after --help / --version, 2 usage error).
std::optional<int> parseOptions(int argc, char** argv, Options& o);

}  // namespace hexapod::run
