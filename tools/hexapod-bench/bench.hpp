#pragma once
// hexapod-bench subcommands. Each lives in its own source file and prints, as its last line,
// one JSON object with its figures.
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace hexapod::bench {

/// What a subcommand runs once the command line is parsed (its options already stored).
using Run = std::function<int()>;

/// Prints a subcommand's figures as its last line: one JSON object, keys in the order given
/// (nlohmann-json writes it; NaN and inf become null).
void printResult(const nlohmann::ordered_json& figures);

/// A file of the source tree by its path from the repository root (e.g.
/// "deploy/geometry/example.pbtxt"): from the working directory, else beside the executable's
/// build tree (build/bin/../..). Empty when neither has it.
std::string findRepoFile(const std::string& rel);

// Each adds its subcommand and options to the bench's App (hexapod::cli: every option
// described, quantities in the unit grammar) and returns what runs when it is chosen.
Run addFk(CLI::App& bench);          // fk.cpp
Run addClosedLoop(CLI::App& bench);  // closed_loop.cpp
Run addRealtime(CLI::App& bench);    // realtime.cpp
Run addTrajectory(CLI::App& bench);  // trajectory.cpp
Run addRecorder(CLI::App& bench);    // recorder.cpp
Run addFaults(CLI::App& bench);      // faults/faults.cpp
Run addTwoHosts(CLI::App& bench);    // two_hosts.cpp
Run addSecurity(CLI::App& bench);    // security.cpp
Run addPrecision(CLI::App& bench);   // precision.cpp

}  // namespace hexapod::bench
