#pragma once
// hexapod-design's command line (CLI11 through hexapod::cli): one subcommand per analysis,
// each with only the options it uses, every quantity with its unit and range-checked.
#include "analyses.hpp"
#include "report.hpp"

#include "hexapod/cli/app.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <limits>
#include <optional>

#include <string>
#include <vector>

namespace hexapod::design_tool {

/// What the command line asks for, filled by parsing (the poses as typed until finish()).
struct Invocation {
  std::string geometry;
  std::string analysis;  ///< the subcommand: an analysis or "all"
  Options options;
  Format format = Format::Text;
  // Poses as typed ("100mm,0,0,0,0,0"); the validators have accepted them.
  std::string steps, from, to, at;
  double elevation = std::numeric_limits<double>::quiet_NaN();  // no single default
  double z = 0;
  bool json = false, csv = false;
};

/// The analyses in the order `all` runs them: name and one line for --help.
const std::vector<std::pair<std::string, std::string>>& analysisNames();

/// Defines the options and subcommands on `app` (after hexapod::cli::applyConventions).
void defineCommandLine(CLI::App& app, Invocation& in);

/// Usage errors CLI11 reports badly, found before it parses: the geometry before the analysis
/// (the order before CLI11) and an option of another analysis. "" when there is none.
std::string usageProblem(const CLI::App& app, const std::vector<std::string>& args);

/// After a successful parse: the subcommand given, the poses in SI, the defaults that depend
/// on the analysis (which slices, the default output folder).
void finish(const CLI::App& app, Invocation& in);

/// The whole command line on a fresh `app`: conventions, definitions, usageProblem, parse,
/// finish. nullopt: run the analysis in `in`; otherwise the exit code (0 after --help or
/// --version, 2 after a usage error, its message on `s.err`).
std::optional<int> parseCommandLine(CLI::App& app, Invocation& in,
                                    const std::vector<std::string>& args,
                                    hexapod::cli::Streams s = {});

}  // namespace hexapod::design_tool
