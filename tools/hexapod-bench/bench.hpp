#pragma once
// hexapod-bench subcommands. Each lives in its own source file and prints, as its last line,
// one JSON object with its figures. args excludes the program and subcommand names.
#include <string>
#include <vector>

namespace hexapod::bench {

using Args = std::vector<std::string>;

int fk(const Args& args);           // fk.cpp
int closedLoop(const Args& args);   // closed_loop.cpp
int realtime(const Args& args);     // realtime.cpp
int trajectory(const Args& args);   // trajectory.cpp
int recorder(const Args& args);     // recorder.cpp

}  // namespace hexapod::bench
