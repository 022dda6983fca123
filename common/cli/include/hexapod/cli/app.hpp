#pragma once
// One command-line convention for every tool and service, on CLI11: --help on stdout with exit
// 0 and every option described, --version, a misspelt option or subcommand named with the
// closest valid one, numbers range-checked, exit 2 on every usage error. Man pages and bash
// completion are generated from the same definitions (hidden --generate-man and
// --generate-bash-completion; cmake/HexapodCli.cmake runs them at build time).
#include "hexapod/cli/quantity.hpp"
#include "hexapod/cli/suggest.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace hexapod::cli {

inline constexpr int kExitBadValue = 1;  ///< a value the program could not use (after parsing)
inline constexpr int kExitUsage = 2;     ///< the command line itself is wrong

/// The project version ("0.1.0"), from CMake's project().
const char* version();

/// Call right after constructing the App, before adding options: help and version flags,
/// the hidden generators, a footer naming the version and the exit status convention.
void applyConventions(CLI::App& app);

struct Streams {
  std::ostream& out = std::cout;
  std::ostream& err = std::cerr;
};

/// Parses the command line. nullopt: carry on. Otherwise the exit code main() returns: 0 after
/// --help, --version or a generator (output on `out`), kExitUsage after a usage error (message
/// on `err`, naming the option and the closest valid option or subcommand).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, Streams s = {});
/// The same for arguments after the program name (tests).
std::optional<int> parse(CLI::App& app, std::vector<std::string> args, Streams s = {});

/// A quantity option's display and range. min/max are SI; `unit` (e.g. "deg") is used to show
/// the default and the range in help and errors.
struct QuantitySpec {
  int per_s = 0;  ///< 1: a velocity (unit/s), 2: acceleration, 3: jerk
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string unit;
};

/// `name VALUE` in the unit grammar, stored in SI in `si` (its value before parsing is the
/// default). Errors (bare number, wrong unit, out of range) are usage errors naming the option.
CLI::Option* addQuantity(CLI::App& app, const std::string& name, double& si, Dimension dim,
                         const std::string& description, const QuantitySpec& spec = {});

/// `--domain N`: a DDS domain id, integer 0..232 (Fast DDS's port mapping ends there).
CLI::Option* addDomain(CLI::App& app, int& domain,
                       const std::string& description = "DDS domain id (0-232)");

/// Candidates closest to `word` (edit distance, case-insensitive; prefixes count as close),
/// best first, at most three; empty when nothing is close.
std::vector<std::string> closest(const std::string& word,
                                 const std::vector<std::string>& candidates);

/// The man page (roff, man(7) macros) of `app` and its subcommands.
std::string manPage(const CLI::App& app);
/// A bash completion script for `app`: subcommands, options per subcommand, files for options
/// whose value is a FILE, DIR or PATH.
std::string bashCompletion(const CLI::App& app);

}  // namespace hexapod::cli
