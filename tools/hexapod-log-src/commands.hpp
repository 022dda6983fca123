#pragma once
// hexapod-log subcommands (one source file each) and their shared options.
#include <string>
#include <vector>

#include "recording.hpp"

namespace hexapod::log {

struct Options {
  std::string command;
  std::string path;  // recording: a segment file or a directory
  // info
  bool json = false;
  bool events = false;  // list every event
  // export / plot
  std::string topic;
  std::string format = "csv";       // csv | jsonl
  std::string output;               // file ("" or "-": stdout); plot: .png or .svg
  std::vector<std::string> fields;  // selection (empty: all)
  TimeRange range;
  bool units = true;  // units in the CSV header / JSON header line
  bool progress = true;
  std::string plotter = "gnuplot";  // gnuplot | matplotlib
  std::string title;
  // replay
  int domain = -1;
  std::vector<std::string> profiles;
  double speed = 1.0;               // 2: twice as fast; 0: as fast as possible
  std::vector<std::string> topics;  // globs; empty: all
  double wait_match_s = 3.0;
};

int info(const Options& o);
int exportTopic(const Options& o);
int plot(const Options& o);
int replay(const Options& o);

}  // namespace hexapod::log
