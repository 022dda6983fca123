// hexapod-run: starts the whole system on this machine as separate processes on a private
// DDS domain, runs a short demo (enable, a few moves, return home) with a live status line,
// ends with a hexapodctl round trip (the TCS interface from its command-line client), prints
// a summary and stops everything it started (also on Ctrl-C). Builds nothing.
// Before it starts anything it measures this machine's timer floor for a second
// (tools/timer-probe): a machine that cannot hold 1 kHz runs the demo in lockstep, so a first run
// does not end in a failure that is the machine's, not the software's; --clock realtime still
// runs in real time, with a warning. The summary prints the floor next to the loop's figures.
//   hexapod-run [--domain N] [--log-dir DIR] [--clock auto|realtime|lockstep] [--profile FILE]
//               [--hold TIME (no demo: hold and report) | --no-demo] [--log-level LEVEL]
//               [--no-cpu-plan (every service on any CPU, no idle poll)]   (--help: every option)
//   hexapod-run --site FILE --host NAME [...]: that host's share of a site, supervised
//               (site_run.hpp, docs/deployment.md)
#include "hexapod/config/site_config.hpp"
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/dds/signals.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/probe/timer_probe.hpp"
#include "live.hpp"
#include "options.hpp"
#include "security_run.hpp"
#include "site_run.hpp"

#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <thread>

namespace hexapod::run {
namespace {

std::atomic<bool> g_stop{false};

struct Step {
  const char* label;
  msg::CommandKind kind;
  double x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg;
};

/// Runs build/bin/hexapodctl against this system, echoing its output: the demo's last step
/// shows the TCS interface from the client a person or a script would use. Returns its exit code.
int hexapodctl(const Options& o, const std::string& profile, const std::string& security,
               const std::string& args) {
  const std::string exe = dds::executableDir() + "/hexapodctl";
  if (access(exe.c_str(), X_OK) != 0) return -1;
  const std::string cmd = exe + " --domain " + std::to_string(o.domain) + " --profile '" + profile +
                          "' " + security + args;
  fmt::print(stderr, "$ hexapodctl {}\n", args.c_str());
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char line[512];
  while (std::fgets(line, sizeof line, p)) fmt::print(stderr, "  {}", line);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

constexpr double kPeriodUs = 1000;  // the loop's 1 kHz

/// The machine's floor for about a second, on every CPU this process may use, before any
/// service runs (so the figure is the machine's, not the loop's load). At normal scheduling,
/// not SCHED_FIFO: the planner, this monitor and hexapodctl run so, and a machine busy with
/// other work starves them first. Measured here with other builds running (load 15-19): a
/// SCHED_FIFO 90 probe missed 0.0 % of periods, a normal one 7-8 % (p99 3.6-4 ms), and the
/// real-time demo failed (StaleSensors) in that state.
probe::TimerFloor measureFloor() {
  probe::TimerProbe p(std::chrono::microseconds(static_cast<int>(kPeriodUs)), 0, 1.0,
                      dds::allowedCpus());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the threads start and settle
  p.reset();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  return p.finish();
}

/// Chooses the clock: auto runs in real time when the floor holds the rate, else in lockstep;
/// an explicit choice is kept (realtime with a warning when the floor does not hold it).
std::string chooseClock(const std::string& asked, const std::optional<std::string>& problem) {
  if (asked == "lockstep" || !problem) return asked == "auto" ? "realtime" : asked;
  if (asked == "realtime") {
    fmt::print(
        stderr,
        "hexapod-run: {}; running in real time as asked (--clock realtime): expect a slow loop, "
        "excursions and perhaps a safe-state stop.\n",
        *problem);
    return "realtime";
  }
  fmt::print(stderr,
             "hexapod-run: {}, so the demo runs in lockstep (the simulator paces the loop); "
             "--clock realtime runs it in real time anyway.\n",
             *problem);
  return "lockstep";
}

/// Starts hexapod-console (deploy/services/console.pbtxt) on `o.console_port` beside the system;
/// it writes its URL, with the session token, to <log-dir>/console.url once it serves the page.
/// A console that cannot start (no executable, the port taken) is a warning: the system runs on.
void startConsole(dds::ProcessGroup& group, const dds::SystemOptions& so, const Options& o) {
  const std::string deploy = so.deploy_dir.empty() ? dds::defaultDeployDir() : so.deploy_dir;
  dds::SystemOptions co = so;
  co.configs = {{"hexapod-console", deploy + "/services/console.pbtxt"}};
  auto cmd = dds::serviceCommand(co, "hexapod-console");
  if (access(cmd[0].c_str(), X_OK) != 0) {
    spdlog::warn("no {}: no operator console (build it: cmake --build build)", cmd[0]);
    return;
  }
  cmd.insert(cmd.end(), {"--port", std::to_string(o.console_port)});
  // Secure: the console commands for the operator on the page (docs/security.md: who commands).
  if (!so.security_dir.empty()) cmd.insert(cmd.end(), {"--identity", "operator"});
  std::error_code ec;
  std::filesystem::remove(o.log_dir + "/console.url", ec);
  group.spawn("hexapod-console", cmd, o.log_dir + "/hexapod-console.out");
}

/// The console's URL once it has written it (within `timeout`), else "".
std::string consoleUrl(dds::ProcessGroup& group, const Options& o,
                       std::chrono::milliseconds timeout) {
  if (o.console_port <= 0) return {};
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until && !g_stop) {
    std::ifstream in(o.log_dir + "/console.url");
    std::string url;
    if (in && std::getline(in, url) && !url.empty()) return url;
    if (!group.running("hexapod-console")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  spdlog::warn(
      "the operator console did not start (see {}/hexapod-console.out; --console-port "
      "picks another port, 0 none)",
      o.log_dir);
  return {};
}

int runMain(int argc, char** argv) {
  Options o;
  if (auto rc = parseOptions(argc, argv, o)) return *rc;
  dds::blockStopSignals();
  dds::onStopSignal([] { g_stop = true; });
  if (!o.site.empty()) {
    // The host's share of a site: same domain on every host (the site's), a run dir per host.
    if (o.domain < 0) o.domain = site::loadSite(o.site).domain_id;
    if (o.log_dir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      o.log_dir = (std::filesystem::current_path() / "run" / (stamp + ("-" + o.host))).string();
    }
    std::filesystem::create_directories(o.log_dir);
    dds::setupLogging("hexapod-run", o.log_dir, o.log_level);
    if (o.clock == "auto")
      o.clock = chooseClock("auto", probe::rateProblem(measureFloor(), kPeriodUs));
    return runSite(o, g_stop);
  }
  if (o.domain < 0) o.domain = 100 + static_cast<int>(getpid() % 100);  // private, 100..199
  if (o.log_dir.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    o.log_dir = (std::filesystem::current_path() / "run" / stamp).string();
  }
  std::filesystem::create_directories(o.log_dir);
  dds::setupLogging("hexapod-run", o.log_dir, o.log_level);
  const RunSecurity sec = prepareSecurity(o);
  const probe::TimerFloor floor = measureFloor();
  const auto problem = probe::rateProblem(floor, kPeriodUs);
  const std::string asked = o.clock;
  o.clock = chooseClock(asked, problem);

  dds::SystemOptions so;
  so.domain_id = o.domain;
  so.log_dir = o.log_dir;
  so.clock = dds::parseClockMode(o.clock);
  so.log_level = o.log_level;
  so.cpu_plan = o.cpu_plan;
  so.security_dir = sec.dir;
  if (!o.profile.empty()) so.profile_file = std::filesystem::absolute(o.profile).string();
  const std::string profile =
      so.profile_file.empty() ? dds::defaultDeployDir() + "/qos/single_host.xml" : so.profile_file;
  spdlog::info("domain {}, {} clock, logs in {}", o.domain, o.clock, o.log_dir);

  dds::ProcessGroup group;
  dds::startSystem(group, so);
  if (o.console_port > 0) startConsole(group, so, o);
  int rc = 0;
  {
    dds::Node node(monitorNode(o, profile, sec));
    dds::Monitor mon(node);
    Live live(node, mon);
    const auto t_start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    };
    auto failed = [&] {
      for (const auto& name : group.poll()) {
        if (name == "hexapod-console") {  // the console is not the system: it runs on
          spdlog::warn("hexapod-console exited with code {} (see {}/hexapod-console.out)",
                       group.exitCode(name), o.log_dir);
          continue;
        }
        spdlog::error("{} exited with code {} (see {}/{}.out)", name, group.exitCode(name),
                      o.log_dir, name);
        return true;
      }
      return false;
    };
    const std::vector<std::string> services = {"hexapod_sim", "encoder_io",  "state_estimator",
                                               "controller",  "actuator_io", "trajectory_planner"};
    if (!mon.waitReady(services, std::chrono::seconds(20)) || failed()) {
      spdlog::error("the system did not come up within 20 s (logs in {})", o.log_dir);
      return 1;
    }
    spdlog::info("all services up after {:.1f} s", elapsed());
    const std::string console_url = consoleUrl(group, o, std::chrono::seconds(10));
    if (!console_url.empty())
      spdlog::info(
          "operator console: {} (commanding needs the token in it; also in {}/console.url)",
          console_url, o.log_dir);
    // Discovery (this participant matching every endpoint) briefly stalls the loop on a small
    // machine: let it finish before closing the loop.
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    // wait for a valid estimate (start-up solve)
    dds::Monitor::waitUntil(
        [&] {
          auto s = mon.state();
          return (s && s->valid()) || g_stop;
        },
        std::chrono::seconds(10));

    auto command = [&](const Step& s, double timeout_s) {
      msg::HexapodCommand c;
      c.kind(s.kind);
      c.target().translation_m({1e-3 * s.x_mm, 1e-3 * s.y_mm, 1e-3 * s.z_mm});
      const double d = M_PI / 180;
      c.target().rotation_rad({s.rx_deg * d, s.ry_deg * d, s.rz_deg * d});
      const auto id = mon.send(c);
      msg::CommandAck ack;
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      bool done = false;
      while (!g_stop && std::chrono::steady_clock::now() < until) {
        if (mon.waitAck(id, {msg::ACK_COMPLETED}, std::chrono::milliseconds(200), &ack)) {
          done = true;
          break;
        }
        live.print(s.label, elapsed());
        if (failed()) break;
      }
      live.finish();
      if (!done) {
        spdlog::error("{}: no completion (timeout or stopped)", s.label);
        return false;
      }
      if (ack.result() != msg::ACK_COMPLETED) {
        spdlog::error("{}: {} ({})", s.label,
                      ack.result() == msg::ACK_REJECTED       ? "rejected"
                      : ack.result() == msg::ACK_UNAUTHORIZED ? "unauthorized"
                                                              : "failed",
                      ack.reason().to_string());
        return false;
      }
      spdlog::info("{}: completed", s.label);
      return true;
    };
    auto settle = [&](const char* label, double seconds) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
      while (!g_stop && std::chrono::steady_clock::now() < until && !failed()) {
        live.print(label, elapsed());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      live.finish();
    };

    const Step steps[] = {
        {"enable", msg::CMD_ENABLE, 0, 0, 0, 0, 0, 0},
        {"move +x 20mm", msg::CMD_MOVE_ABSOLUTE, 20, 0, 0, 0, 0, 0},
        {"move y z rx", msg::CMD_MOVE_ABSOLUTE, 0, -10, 10, 0.2, 0, 0},
        {"move rz", msg::CMD_MOVE_ABSOLUTE, 5, 5, -5, 0, -0.1, 0.3},
        {"home", msg::CMD_HOME, 0, 0, 0, 0, 0, 0},
    };
    Outcome outcome;
    outcome.mode = o.hold ? RunMode::Hold : o.demo ? RunMode::Demo : RunMode::NoDemo;
    bool ok = command(steps[0], 5);
    if (!ok) outcome.failed_step = steps[0].label;
    mon.resetStats();
    if (outcome.mode == RunMode::Hold && ok) {
      spdlog::info(
          "holding {:.0f} s; command it from another shell: export HEXAPOD_DOMAIN={}{}; "
          "build/bin/hexapodctl status | move x=10mm | move --relative rz=0.05deg | home | --help",
          o.hold_s, o.domain, sec.dir.empty() ? "" : " HEXAPOD_SECURITY=" + sec.dir);
      const double t0 = elapsed();
      settle("holding, commands from other shells", o.hold_s);
      outcome.held_s = elapsed() - t0;
    } else if (outcome.mode == RunMode::Demo) {
      for (std::size_t i = 1; ok && !g_stop && i < std::size(steps); ++i) {
        ok = command(steps[i], 60);
        if (!ok) outcome.failed_step = steps[i].label;
      }
      if (ok && !g_stop) settle("settle", 2.0);
      // The same over the TCS interface, from the command-line client (when it was built).
      if (ok && !g_stop && access((dds::executableDir() + "/hexapodctl").c_str(), X_OK) == 0) {
        fmt::print(
            stderr,
            "hexapodctl round trip (the TCS interface; exit codes 0 completed, 1 rejected):\n");
        const std::string ctl_sec = hexapodctlSecurityArgs(sec);
        ok = hexapodctl(o, profile, ctl_sec, "move --relative x=2mm rz=0.02deg") == 0 &&
             hexapodctl(o, profile, ctl_sec, "move x=500mm") ==
                 1 &&  // outside the workspace: rejected, nothing moves
             hexapodctl(o, profile, ctl_sec, "home") == 0 &&
             hexapodctl(o, profile, ctl_sec, "status") == 0;
        if (!ok) {
          spdlog::error("hexapodctl round trip failed (see above)");
          outcome.failed_step = "the hexapodctl round trip";
        }
      }
    }
    outcome.ok = ok;
    outcome.interrupted = g_stop;
    const auto stats = mon.loopStats();
    double um = NAN, urad = NAN;
    poseError(mon, um, urad);
    fmt::print("\nhexapod-run summary (domain {}, {} clock, logs {})\n", o.domain, o.clock,
               o.log_dir);
    fmt::print("{}\n", outcomeLine(outcome));
    fmt::print("{}\n", securityLine(sec));
    if (!console_url.empty()) fmt::print("  operator console:    {}\n", console_url);
    if (asked == "auto" && problem)
      fmt::print("  clock:               lockstep, because {}\n", *problem);
    if (asked == "realtime" && problem)
      fmt::print("  clock:               realtime as asked, though {}\n", *problem);
    fmt::print(
        "  machine floor:       {:.2f} % of 1 ms timer periods missed, wake p50 {:.0f} us, p99 "
        "{:.0f} us, "
        "max {:.0f} us ({} wakes on {} CPUs at normal priority, before the start)\n",
        100 * floor.late_fraction, floor.wake.p50_us, floor.wake.p99_us, floor.wake.max_us,
        floor.wakes, floor.threads);
    fmt::print("  final pose error:    {:.4f} um, {:.4f} urad (simulator truth vs setpoint)\n", um,
               urad);
    fmt::print("  loop rate:           {:.1f} Hz over {:.1f} s ({} sensor samples, {} commands)\n",
               stats.loop_rate_hz, stats.window_s, stats.cycles, stats.commands);
    fmt::print("  in time (< 1 ms):    {:.4f}\n",
               stats.latency.count
                   ? static_cast<double>(stats.in_time) / static_cast<double>(stats.latency.count)
                   : 0.0);
    fmt::print("  latency sensor->cmd: p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us\n",
               stats.latency.p50_us, stats.latency.p99_us, stats.latency.max_us);
    fmt::print("  raw DDS hop:         p50 {:.0f} us, p99 {:.0f} us\n", stats.raw_hop.p50_us,
               stats.raw_hop.p99_us);
    std::fflush(stdout);
    rc = (ok || g_stop) ? 0 : 1;
  }
  group.stopAll();
  for (const auto& c : group.children()) spdlog::info("{} exit {}", c.name, group.exitCode(c.name));
  return rc;
}

}  // namespace
}  // namespace hexapod::run

int main(int argc, char** argv) {
  try {
    return hexapod::run::runMain(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexapod-run: {}\n", e.what());
    return 1;
  }
}
