#include "options.hpp"

#include "hexapod/cli/app.hpp"

#include <cstdio>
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
  app.add_option("--console-port", o.console_port,
                 "Port of the operator console (hexapod-console, on 127.0.0.1); 0: no console. "
                 "Its URL with the session token is printed and written to <log-dir>/console.url")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535))
      ->type_name("PORT");
  app.add_option("--log-level", o.log_level, "Log level of every service")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "err", "critical", "off"}))
      ->type_name("LEVEL");
  auto* site = app.add_option("--site", o.site,
                              "Site description (deploy/site/*.pbtxt): start and supervise the "
                              "services of --host only, with profiles generated from the site, "
                              "until SIGINT/SIGTERM or --hold (no demo; docs/deployment.md)")
                   ->type_name("FILE")
                   ->check(CLI::ExistingFile);
  auto* host = app.add_option("--host", o.host, "The site's host to run (with --site)")
                   ->type_name("NAME")
                   ->needs(site);
  site->needs(host);
  std::vector<std::string> prios;
  app.add_option("--rt-priority", prios,
                 "With --site: SERVICE=N runs that service at SCHED_FIFO priority N (1-99) "
                 "instead of its config's; repeatable")
      ->type_name("SERVICE=N")
      ->needs(site);
  bool no_cpu_plan = false, no_demo = false;
  app.add_flag("--no-cpu-plan", no_cpu_plan, "Every service on any CPU, no idle poll");
  app.add_flag("--no-demo", no_demo, "No demo: start every service, enable, report and stop")
      ->excludes(hold);
  app.add_flag("--secure", o.secure,
               "DDS-Security: throw-away identities for every service and role made with "
               "tools/hexapod-pki into <log dir>/pki, signed governance and permissions "
               "(deploy/security); with --site: a one-host site whose security is plain. Without "
               "it: plain DDS, with a warning");
  site->excludes("--profile");
  if (auto rc = cli::parse(app, argc, argv)) return rc;
  for (const auto& p : prios) {
    const auto eq = p.find('=');
    int n = 0;
    try {
      n = eq == std::string::npos ? 0 : std::stoi(p.substr(eq + 1));
    } catch (const std::exception&) {
      n = 0;
    }
    if (eq == 0 || eq == std::string::npos || n < 1 || n > 99) {
      std::fprintf(stderr, "hexapod-run: --rt-priority %s: must be SERVICE=N with N in 1..99\n",
                   p.c_str());
      return 2;
    }
    o.rt_priorities.emplace_back(p.substr(0, eq), n);
  }
  o.cpu_plan = !no_cpu_plan;
  o.demo = !no_demo;
  o.hold = hold->count() > 0;
  return std::nullopt;
}

}  // namespace hexapod::run
