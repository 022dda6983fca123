#pragma once
// hexapod-bench subcommands. Each lives in its own source file and prints, as its last line,
// one JSON object with its figures. args excludes the program and subcommand names.
#include <nlohmann/json_fwd.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::bench {

using Args = std::vector<std::string>;

/// The value after option args[i] (advancing i past it); `what` prefixes the error, e.g.
/// "trajectory: --settle needs a value".
inline const std::string& optionValue(const Args& args, std::size_t& i,
                                      const std::string& what = {}) {
  if (i + 1 >= args.size()) throw std::invalid_argument(what + args[i] + " needs a value");
  return args[++i];
}

/// Prints a subcommand's figures as its last line: one JSON object, keys in the order given
/// (nlohmann-json writes it; NaN and inf become null).
void printResult(const nlohmann::ordered_json& figures);

int fk(const Args& args);          // fk.cpp
int closedLoop(const Args& args);  // closed_loop.cpp
int realtime(const Args& args);    // realtime.cpp
int trajectory(const Args& args);  // trajectory.cpp
int recorder(const Args& args);    // recorder.cpp

}  // namespace hexapod::bench
