#include "options.hpp"

#include "hexapod/cli/app.hpp"

#include <limits>

namespace hexapod::run {

std::optional<int> parseOptions(int argc, char** argv, Options& o) {
  CLI::App app(
      "Starts the whole hexapod system in simulation on this machine (separate processes on a "
      "private DDS domain), runs a short demo with a live status line, prints a summary and "
      "stops everything it started.",
      "hexapod-run");
  cli::applyConventions(app);
  cli::addDomain(app, o.domain, "DDS domain id (0-232); default: 100 + pid % 100");
  app.add_option("--log-dir", o.log_dir, "Logs of every service in DIR; default: run/<time>")
      ->type_name("DIR");
  app.add_option("--clock", o.clock,
                 "auto (realtime when this machine's timer floor holds 1 kHz, else lockstep), "
                 "realtime or lockstep")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "realtime", "lockstep"}))
      ->type_name("CLOCK");
  app.add_option("--profile", o.profile,
                 "Fast DDS XML profiles file; default: deploy/qos/single_host.xml")
      ->type_name("FILE");
  auto* hold = cli::addQuantity(app, "--hold", o.hold_s, cli::Dimension::Time,
                                "No demo: enable, then hold this long for commands from other "
                                "shells (hexapodctl), e.g. 10s or 10min",
                                {0, 0.0, std::numeric_limits<double>::infinity(), "s"});
  app.add_option("--log-level", o.log_level, "Log level of every service")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "err", "critical", "off"}))
      ->type_name("LEVEL");
  bool no_cpu_plan = false, no_demo = false;
  app.add_flag("--no-cpu-plan", no_cpu_plan, "Every service on any CPU, no idle poll");
  app.add_flag("--no-demo", no_demo, "No demo: start every service, enable, report and stop")
      ->excludes(hold);
  if (auto rc = cli::parse(app, argc, argv)) return rc;
  o.cpu_plan = !no_cpu_plan;
  o.demo = !no_demo;
  o.hold = hold->count() > 0;
  return std::nullopt;
}

}  // namespace hexapod::run
