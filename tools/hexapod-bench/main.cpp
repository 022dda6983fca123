// hexapod-bench: benchmarks (not timed tests). Usage: hexapod-bench <subcommand> [options];
// `hexapod-bench --help` lists the subcommands, `hexapod-bench <subcommand> --help` its options.
#include "bench.hpp"

#include "hexapod/cli/app.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>
#include <vector>

namespace hexapod::bench {
void printResult(const nlohmann::ordered_json& figures) {
  // stdout is also the human-readable report: flush it first so the JSON is the last line.
  std::fflush(stdout);
  std::fputs((figures.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n")
                 .c_str(),
             stdout);
  std::fflush(stdout);
}

std::string findRepoFile(const std::string& rel) {
  namespace fs = std::filesystem;
  if (fs::exists(rel)) return rel;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path p = exe.parent_path() / ".." / ".." / rel;
  return fs::exists(p) ? p.lexically_normal().string() : std::string();
}
}  // namespace hexapod::bench

namespace {

using Add = hexapod::bench::Run (*)(CLI::App&);

// The subcommands built in (CMakeLists.txt: one define per subcommand source).
const std::vector<Add>& subcommands() {
  static const std::vector<Add> table = {
#ifdef HEXAPOD_BENCH_FK
      &hexapod::bench::addFk,
#endif
#ifdef HEXAPOD_BENCH_CLOSED_LOOP
      &hexapod::bench::addClosedLoop,
#endif
#ifdef HEXAPOD_BENCH_REALTIME
      &hexapod::bench::addRealtime,
#endif
#ifdef HEXAPOD_BENCH_TRAJECTORY
      &hexapod::bench::addTrajectory,
#endif
#ifdef HEXAPOD_BENCH_RECORDER
      &hexapod::bench::addRecorder,
#endif
#ifdef HEXAPOD_BENCH_FAULTS
      &hexapod::bench::addFaults,
#endif
#ifdef HEXAPOD_BENCH_TWO_HOSTS
      &hexapod::bench::addTwoHosts,
#endif
#ifdef HEXAPOD_BENCH_SECURITY
      &hexapod::bench::addSecurity,
#endif
#ifdef HEXAPOD_BENCH_PRECISION
      &hexapod::bench::addPrecision,
#endif
  };
  return table;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = hexapod::cli;
  CLI::App app(
      "Benchmarks of the hexapod software (not timed tests): each subcommand prints its "
      "figures, the last line one JSON object.",
      "hexapod-bench");
  cli::applyConventions(app);
  app.require_subcommand(1, 1);
  std::vector<std::pair<CLI::App*, hexapod::bench::Run>> runs;
  for (Add add : subcommands()) {
    auto run = add(app);
    runs.emplace_back(app.get_subcommands([](const CLI::App*) { return true; }).back(),
                      std::move(run));
  }
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  for (const auto& [sub, run] : runs) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const std::exception& e) {
      fmt::print(stderr, "hexapod-bench {}: {}\n", sub->get_name(), e.what());
      return cli::kExitBadValue;
    }
  }
  return cli::kExitUsage;  // require_subcommand makes this unreachable
}
