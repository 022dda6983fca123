#pragma once
// hexapod-run's command line (hexapod::cli: --help, --version, exit 2 naming the option).
#include <optional>
#include <string>

namespace hexapod::run {

struct Options {
  int domain = -1;
  std::string log_dir, profile, clock = "auto", log_level = "info";
  double hold_s = 0;
  bool cpu_plan = true;
  bool demo = true;   ///< false: --no-demo (start, enable, report, stop)
  bool hold = false;  ///< --hold given: no demo, hold hold_s
};

/// nullopt: run with `o`; otherwise the exit code (0 after --help / --version, 2 usage error).
std::optional<int> parseOptions(int argc, char** argv, Options& o);

}  // namespace hexapod::run
