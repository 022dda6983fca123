// hexapod-kin: batch kinematics over JSON lines (issue 2 section 3, docs/kinematics.md).
// Usage: hexapod-kin fk|ik|forces|resolution < requests.jsonl > answers.jsonl
#include "commands.hpp"

#include "hexapod/cli/app.hpp"

#include <cstdio>
#include <iostream>
#include <string>

namespace {

struct Command {
  const char* name;
  const char* description;
};

constexpr Command kCommands[] = {
    {"fk",
     "Forward kinematics: leg lengths -> platform pose (similar geometry: every real solution; "
     "general: tracked from 'near', or a global search)"},
    {"ik", "Inverse kinematics: platform pose -> leg lengths"},
    {"forces", "Actuator forces from the virtual (sensor-leg) forces at a pose"},
    {"resolution",
     "Leg-length change per single step along and about the base axes (exact inverse "
     "kinematics)"},
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Batch kinematics over JSON lines: one JSON request per line on stdin, one JSON answer per "
      "line on stdout, in order, SI units. A malformed or impossible request gives "
      "{\"error\": \"...\"} and processing goes on. The fields are in docs/kinematics.md.",
      "hexapod-kin");
  hexapod::cli::applyConventions(app);
  app.footer("exit codes: 0 input read to the end (errors are answer lines), 2 usage error");
  app.require_subcommand(0, 1);  // none is reported below, naming the commands
  for (const auto& c : kCommands) app.add_subcommand(c.name, c.description);
  if (const auto rc = hexapod::cli::parse(app, argc, argv)) return *rc;
  if (app.get_subcommands().empty()) {
    std::fprintf(stderr,
                 "hexapod-kin: no command given (commands: fk, ik, forces, resolution)\n"
                 "Run 'hexapod-kin --help' for the options.\n");
    return hexapod::cli::kExitUsage;
  }
  const std::string command = app.get_subcommands().front()->get_name();
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    const std::string answer = hexapod::kin::handleRequest(command, line);
    std::fwrite(answer.data(), 1, answer.size(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  return 0;
}
