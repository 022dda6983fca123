// hexapod-bench: benchmarks (not timed tests). Usage: hexapod-bench <subcommand> [options].
#include "bench.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <map>

namespace hexapod::bench {
void printResult(const nlohmann::ordered_json& figures) {
  // stdout is also the human-readable report: flush it first so the JSON is the last line.
  std::fflush(stdout);
  std::fputs((figures.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n")
                 .c_str(),
             stdout);
  std::fflush(stdout);
}
}  // namespace hexapod::bench

namespace {

using Fn = int (*)(const hexapod::bench::Args&);

const std::map<std::string, Fn>& subcommands() {
  static const std::map<std::string, Fn> table = {
#ifdef HEXAPOD_BENCH_FK
      {"fk", &hexapod::bench::fk},
#endif
#ifdef HEXAPOD_BENCH_CLOSED_LOOP
      {"closed-loop", &hexapod::bench::closedLoop},
#endif
#ifdef HEXAPOD_BENCH_REALTIME
      {"realtime", &hexapod::bench::realtime},
#endif
#ifdef HEXAPOD_BENCH_TRAJECTORY
      {"trajectory", &hexapod::bench::trajectory},
#endif
#ifdef HEXAPOD_BENCH_RECORDER
      {"recorder", &hexapod::bench::recorder},
#endif
  };
  return table;
}

void usage() {
  fmt::print(stderr, "usage: hexapod-bench <subcommand> [options]\nsubcommands:");
  for (const auto& [name, fn] : subcommands()) fmt::print(stderr, " {}", name.c_str());
  fmt::print(stderr, "\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage();
    return 2;
  }
  const auto it = subcommands().find(argv[1]);
  if (it == subcommands().end()) {
    fmt::print(stderr, "hexapod-bench: unknown subcommand '{}'\n", argv[1]);
    usage();
    return 2;
  }
  try {
    return it->second(hexapod::bench::Args(argv + 2, argv + argc));
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexapod-bench {}: {}\n", argv[1], e.what());
    return 1;
  }
}
