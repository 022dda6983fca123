#pragma once
// hexapod-log subcommands (one source file each) and their shared options.
#include <stdexcept>
#include <string>
#include <vector>

#include "recording.hpp"

namespace hexapod::log {

// A command-line value a verb refuses (exit 2, like the parser's own errors).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Options {
  std::string command;
  std::string path;  // recording: a segment file or a directory
  // info
  bool json = false;
  bool events = false;  // list every event
  // export / plot
  std::string topic;
  std::string format = "csv";       // csv | jsonl | mcap
  std::string output;               // file ("" or "-": stdout); plot: .png or .svg
  std::vector<std::string> fields;  // selection (empty: all)
  TimeRange range;
  bool units = true;  // units in the CSV header / JSON header line
  bool progress = true;
  std::string plotter = "gnuplot";  // gnuplot | matplotlib
  std::string title;
  std::vector<std::string>
      plot_units;             // plot: display units (mm, urad, ...); empty: chosen per panel
  std::string time = "auto";  // plot x axis: auto | source | sim | reception
  // replay
  int domain = -1;
  std::vector<std::string> profiles;
  double speed = 1.0;               // 2: twice as fast; 0: as fast as possible
  std::vector<std::string> topics;  // globs; empty: all
  double wait_match_s = 3.0;
};

int info(const Options& o);
int topics(const Options& o);
int fields(const Options& o);
int exportTopic(const Options& given);
int plot(const Options& given);
int replay(const Options& o);

// Checks shared by the verbs (topics.cpp). Each throws std::runtime_error with the message.
// Why `topic` has no samples: not in the recording (the real topics listed, closest first) or
// none in the time range.
std::string noTopic(Recording& rec, const std::string& topic);
// Every selected field names a field of the type (else the real ones, closest first); returns
// the selection with the plot names the `fields` verb shows ("estimated.x") as field paths.
std::vector<std::string> checkFields(const telemetry::TypeDecoder& dec, const std::string& topic,
                                     const std::vector<std::string>& fields);
// The decoder of the topic's type (the first sample's), or an error naming what is missing.
const telemetry::TypeDecoder& topicDecoder(Recording& rec, const std::string& topic);
// Axis names of the pose types: "target.translation_m[0]" -> "target.x", "pose.quaternion[0]"
// -> "pose.qw"; other paths unchanged.
std::string plotName(const std::string& path);

int exportMcap(const Options& o);  // export --format mcap (export_mcap.cpp)

}  // namespace hexapod::log
