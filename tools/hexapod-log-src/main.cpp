// hexapod-log: look at recorder files. See docs/telemetry.md. The command line is CLI11 through
// hexapod::cli: one subcommand per verb, times in the unit grammar (--from 10s).
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "hexapod/cli/app.hpp"

namespace {

using hexapod::cli::Dimension;
using hexapod::log::Options;

CLI::App* verb(CLI::App& app, Options& o, const std::string& name, const std::string& what) {
  CLI::App* sub = app.add_subcommand(name, what);
  sub->add_option("RECORDING", o.path, "A recording: a folder of recorder segments, or one .hxr")
      ->required();
  sub->callback([&o, name] { o.command = name; });
  return sub;
}

void timeRange(CLI::App& sub, Options& o) {
  hexapod::cli::addQuantity(sub, "--from", o.range.from_s, Dimension::Time,
                            "Start, time since the recording's first sample",
                            {0, 0, INFINITY, "s"});
  hexapod::cli::addQuantity(sub, "--to", o.range.to_s, Dimension::Time,
                            "End, time since the recording's first sample", {0, 0, INFINITY, "s"});
}

void fieldList(CLI::App& sub, Options& o, const std::string& what) {
  sub.add_option("--fields", o.fields, what)->delimiter(',')->type_name("FIELD,...");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app(
      "Looks at recorder files: contents, fields, exports (CSV, JSON lines, MCAP), plots, replay",
      "hexapod-log");
  hexapod::cli::applyConventions(app);
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 ok, 1 error (a path that is not a recording, a wrong topic or field), 2 "
      "usage, 3 damaged records found (info), 4 DDS setup (replay). See docs/telemetry.md.");

  CLI::App* info = verb(app, o, "info",
                        "Topics, types, counts, rates, time span, gaps and read "
                        "problems per segment");
  info->add_flag("--json", o.json, "One JSON object instead of tables");
  info->add_flag("--events", o.events, "List every recorded event");

  verb(app, o, "topics", "Each topic: its type, sample count and time span");

  CLI::App* fields = verb(app, o, "fields", "Each field of a topic's type: path, type, unit");
  fields->add_option("TOPIC", o.topic, "The topic, e.g. hexapod/PlatformState")->required();

  CLI::App* exp = verb(app, o, "export",
                       "One topic's decoded fields as CSV or JSON lines, or every topic as MCAP");
  exp->add_option("--topic", o.topic,
                  "The topic (csv, jsonl: required, or a pattern with * for topics of one type, "
                  "e.g. 'hexapod/Health/*'; mcap: only this one)");
  exp->add_option("--format", o.format, "Output format")
      ->check(CLI::IsMember({"csv", "jsonl", "mcap"}))
      ->capture_default_str();
  fieldList(*exp, o, "Fields to export (a struct or array selects its members; default all)");
  timeRange(*exp, o);
  exp->add_option("-o,--output", o.output, "Output file (csv, jsonl: default stdout)")
      ->type_name("FILE");
  exp->add_flag("!--no-units", o.units, "Bare field names, no units in the header");
  exp->add_flag("!--no-progress", o.progress, "No progress lines on stderr");

  CLI::App* plot =
      verb(app, o, "plot", "Fields of one topic against time, one panel per field, to PNG or SVG");
  plot->add_option("--topic", o.topic, "The topic")->required();
  fieldList(*plot, o, "Fields to plot, one panel each (a struct or array selects its members)");
  plot->get_option("--fields")->required();
  plot->add_option("-o,--output", o.output,
                   "Output .png or .svg (default hexapod-log-<topic>.png); its path is printed")
      ->type_name("FILE");
  timeRange(*plot, o);
  plot->add_option("--unit", o.plot_units,
                   "Display units, a length and an angle one (m, mm, um, nm; rad, mrad, urad, "
                   "deg, arcmin, arcsec; default chosen per panel)")
      ->delimiter(',')
      ->type_name("UNIT,...");
  plot->add_option("--time", o.time,
                   "x axis: the sample's source time, the simulated time of a lockstep run, the "
                   "reception time, or auto (simulated time in lockstep, else source time)")
      ->check(CLI::IsMember({"auto", "source", "sim", "reception"}))
      ->capture_default_str();
  plot->add_option("--plotter", o.plotter, "gnuplot or matplotlib (/usr/bin/python3)")
      ->check(CLI::IsMember({"gnuplot", "matplotlib"}))
      ->capture_default_str();
  plot->add_option("--title", o.title, "Title (default: the topic and its type)");

  CLI::App* replay = verb(app, o, "replay", "Publishes a recording back to DDS");
  hexapod::cli::addDomain(*replay, o.domain)->required();
  replay
      ->add_option("--profile", o.profiles,
                   "Fast DDS profiles XML (default deploy/qos/recorder.xml); repeatable")
      ->type_name("FILE");
  replay
      ->add_option("--speed", o.speed,
                   "Replay speed factor: 2 twice as fast, 0 as fast as "
                   "possible")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  replay->add_option("--topics", o.topics, "Topics to replay (globs; default all)")
      ->delimiter(',')
      ->type_name("GLOB,...");
  timeRange(*replay, o);
  hexapod::cli::addQuantity(*replay, "--wait-match", o.wait_match_s, Dimension::Time,
                            "How long to wait for subscribers before the first sample",
                            {0, 0, 3600, "s"});

  if (auto rc = hexapod::cli::parse(app, argc, argv)) return *rc;
  if (o.range.to_s < o.range.from_s) {
    fmt::print(stderr, "hexapod-log {}: --to is before --from\n", o.command);
    return hexapod::cli::kExitUsage;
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
    fmt::print(stderr, "hexapod-log {}: {}\n", o.command, e.what());
    return hexapod::cli::kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexapod-log {}: {}\n", o.command, e.what());
    return hexapod::cli::kExitBadValue;
  }
  return hexapod::cli::kExitUsage;
}
