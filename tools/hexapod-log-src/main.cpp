// hexapod-log: look at recorder files. See docs/telemetry.md.
#include <fmt/core.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "commands.hpp"

namespace {

void usage() {
  fmt::print(
      stderr,
      "usage: hexapod-log <command> RECORDING [options]   (RECORDING: a .hxr segment or a "
      "directory)\n"
      "  info    [--json] [--events]\n"
      "          topics, types, counts, rates, time span, gaps and read problems per segment\n"
      "  export  --topic T [--format csv|jsonl] [--fields a,b.c] [--from S] [--to S] [-o FILE]\n"
      "          [--no-units] [--no-progress]      decoded fields (times: s since the first "
      "sample)\n"
      "  plot    --topic T --fields a,b -o OUT.png|OUT.svg [--from S] [--to S]\n"
      "          [--plotter gnuplot|matplotlib] [--title TEXT]\n"
      "  replay  --domain N [--profile XML]... [--speed X (0: max)] [--topics GLOB,...]\n"
      "          [--from S] [--to S] [--wait-match S]\n"
      "exit status: 0 ok, 1 error, 2 usage, 3 damaged records found (info), 4 DDS setup\n");
}

}  // namespace

int main(int argc, char** argv) {
  using hexapod::log::Options;
  if (argc < 3 || argv[1][0] == '-') {
    usage();
    return 2;
  }
  Options o;
  o.command = argv[1];
  o.path = argv[2];
  int first = 3;
  if (o.command == "fields" && argc > 3) o.topic = argv[first++];
  try {
    for (int i = first; i < argc; ++i) {
      const std::string k = argv[i];
      auto val = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument("missing value after " + k);
        return argv[++i];
      };
      if (k == "--json")
        o.json = true;
      else if (k == "--events")
        o.events = true;
      else if (k == "--topic")
        o.topic = val();
      else if (k == "--format")
        o.format = val();
      else if (k == "-o" || k == "--output")
        o.output = val();
      else if (k == "--fields")
        o.fields = hexapod::log::splitList(val());
      else if (k == "--from")
        o.range.from_s = std::stod(val());
      else if (k == "--to")
        o.range.to_s = std::stod(val());
      else if (k == "--no-units")
        o.units = false;
      else if (k == "--no-progress")
        o.progress = false;
      else if (k == "--plotter")
        o.plotter = val();
      else if (k == "--unit")
        for (auto& u : hexapod::log::splitList(val())) o.plot_units.push_back(u);
      else if (k == "--time")
        o.time = val();
      else if (k == "--title")
        o.title = val();
      else if (k == "--domain")
        o.domain = std::stoi(val());
      else if (k == "--profile")
        o.profiles.push_back(val());
      else if (k == "--speed")
        o.speed = std::stod(val());
      else if (k == "--topics")
        o.topics = hexapod::log::splitList(val());
      else if (k == "--wait-match")
        o.wait_match_s = std::stod(val());
      else
        throw std::invalid_argument("unknown option " + k);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexapod-log: {}\n", e.what());
    usage();
    return 2;
  }
  if (o.profiles.empty()) {
    const std::string def = std::string(HEXAPOD_SOURCE_DIR) + "/deploy/qos/recorder.xml";
    if (std::filesystem::exists(def)) o.profiles.push_back(def);
  }
  try {
    if (o.command == "info") return hexapod::log::info(o);
    if (o.command == "topics") return hexapod::log::topics(o);
    if (o.command == "fields") return hexapod::log::fields(o);
    if (o.command == "export") return hexapod::log::exportTopic(o);
    if (o.command == "plot") return hexapod::log::plot(o);
    if (o.command == "replay") return hexapod::log::replay(o);
  } catch (const hexapod::log::UsageError& e) {
    fmt::print(stderr, "hexapod-log {}: {}\n", o.command.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexapod-log {}: {}\n", o.command.c_str(), e.what());
    return 1;
  }
  fmt::print(stderr, "hexapod-log: unknown command '{}'\n", o.command.c_str());
  usage();
  return 2;
}
