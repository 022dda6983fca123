// hexapod-design: the design paper's analyses (seed 001) from a geometry file.
//   hexapod-design <analysis> <geometry.pbtxt> [options] [--json | --csv]
// The command line is in command_line.cpp (--help); see docs/design-tools.md.
#include "command_line.hpp"
#include "hexapod/cli/app.hpp"

#include <iostream>

namespace {

using namespace hexapod;
using namespace hexapod::design_tool;

using Analysis = std::vector<Section> (*)(const Context&);

Analysis analysisFunction(const std::string& name) {
  static const std::vector<std::pair<std::string, Analysis>> a = {
      {"legs", analyseLegs},
      {"resolution", analyseResolution},
      {"reverse-resolution", analyseReverseResolution},
      {"joint-angles", analyseJointAngles},
      {"loads", analyseLoads},
      {"stiffness", analyseStiffness},
      {"conditioning", analyseConditioning},
      {"crb", analyseCrb},
      {"workspace", analyseWorkspace},
  };
  for (const auto& [n, fn] : a)
    if (n == name) return fn;
  return nullptr;
}

int run(int argc, char** argv) {
  CLI::App app("", "hexapod-design");
  Invocation in;
  if (const auto code = parseCommandLine(app, in, std::vector<std::string>(argv + 1, argv + argc)))
    return *code;

  Context context{loadGeometry(in.geometry), {}, in.options};
  context.model = toDesignModel(context.geometry);
  Report report;
  report.geometry = in.geometry;
  for (const auto& [name, help] : analysisNames()) {
    if (in.analysis == "all" || name == in.analysis)
      report.analyses.emplace_back(name, analysisFunction(name)(context));
  }
  write(report, in.format, std::cout);
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "hexapod-design: error: writing the output failed\n";
    return cli::kExitBadValue;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const hexapod::ConfigError& e) {
    std::cerr << "hexapod-design: " << e.what() << "\n";
    return cli::kExitBadValue;
  } catch (const std::exception& e) {
    std::cerr << "hexapod-design: error: " << e.what() << "\n";
    return cli::kExitBadValue;
  } catch (...) {
    std::cerr << "hexapod-design: error: unknown failure\n";
    return cli::kExitBadValue;
  }
}
