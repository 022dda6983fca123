// hexapod-bench realtime [--seconds TIME] [--domain N] [--log-dir DIR] [--warmup TIME] [--dump
// FILE]
//                        [--no-timer-probe] [--no-cpu-plan] [--console CLIENTS]
// Starts the whole system (real-time clock, 1 kHz) as separate processes on a private domain,
// enables the loop, holds for N seconds and measures, from a participant of its own:
//   cycles            sensor samples (SensorLengths) in the window
//   in_time_fraction  commands received within one period (1 ms) of their sensor sample / cycles
//   latency_us_*      SensorLengths source time (encoder_io read the sample) -> ActuatorCommand
//                     received here (the same hop actuator_io makes): p50, p99, max
//   raw_hop_us_*      SensorLengths publish -> received here: one Fast DDS hop, same run
//   in_time_fraction_by_seq  the same question per sensor sample, by source_seq: of the
//                     samples between the first and last commanded one, the fraction answered by
//                     a command received within 1 ms (a sample that got no command, or only a
//                     late or stale one, counts against; hold commands repeating an old sample
//                     cannot raise it above 1, as they can in_time_fraction before its clamp)
//   in_time_fraction_of_periods  sensor samples answered in time (as by_seq) / wall-clock
//                     periods in the window: a period in which the simulator produced no sample
//                     at all (it skips ticks it woke too late for) counts against, as it does in
//                     timer_late_fraction
//   stalls_50ms       gaps of more than 50 ms between received commands (whole-machine stalls)
//   timer_*           the machine's own floor in the same window (tools/timer-probe): a bare
//                     SCHED_FIFO thread per CPU waking at 1 kHz; timer_late_fraction = wakes more
//                     than one period late. The loop needs ~4 such wakes per cycle, so it cannot be
//                     in time more often than 1 - timer_late_fraction allows. timer_threads (one
//                     per CPU), timer_realtime (false: SCHED_FIFO was refused),
//                     timer_late_fraction_by_cpu {"cpu": fraction} (the loop's CPU, idle-polled
//                     under the CPU plan, is the one that counts for the loop)
//   --dump FILE       every command received in the window as CSV (recv_ns, source_ns,
//                     source_seq, force, fault) to see when the late ones come
//   --no-timer-probe  leave the probe out (the timer_* keys are then 0)
//   --no-cpu-plan     every service on any CPU, no idle poll (deploy's common.cpus / idle_poll
//                     ignored; key cpu_plan false); by default this participant runs on
//                     actuator_io's CPUs, whose receive of the command it stands in for
//   --console CLIENTS also runs hexapod-console (any free port) with CLIENTS WebSocket clients on
//                     its stream through the window (tools/console-load, /usr/bin/python3,
//                     python3-websocket): console_frames_per_s_min / _median against
//                     console_rate_hz, console_lag_ms_p50 / _max (frame arrival at a client
//                     minus the estimate's source time). Run it with and without in one session
//                     to see what the console costs the loop (docs/console.md).
// Last line: one JSON object.
#include "bench.hpp"
#include "hexapod/cli/app.hpp"
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/dds/signals.hpp"
#include "hexapod/probe/timer_probe.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hexapod::bench {

namespace {
std::atomic<bool> g_interrupted{false};
using probe::TimerFloor;
using probe::TimerProbe;

struct RealtimeOptions {
  double seconds = 60, warmup = 2;
  int domain = 100 + static_cast<int>(getpid() % 50) + 50;  // 150..199
  std::string log_dir, dump;
  bool no_timer_probe = false, no_cpu_plan = false;
  int console_clients = 0;  ///< > 0: hexapod-console and this many stream clients in the window
};

/// Starts hexapod-console beside the system (port 0: any free one) and returns its URL.
std::string startConsole(dds::ProcessGroup& group, const dds::SystemOptions& so) {
  dds::SystemOptions co = so;
  co.configs = {{"hexapod-console", dds::defaultDeployDir() + "/services/console.pbtxt"}};
  auto cmd = dds::serviceCommand(co, "hexapod-console");
  cmd.insert(cmd.end(), {"--port", "0"});
  const std::string url_file = so.log_dir + "/console.url";
  std::error_code ec;
  std::filesystem::remove(url_file, ec);
  group.spawn("hexapod-console", cmd, so.log_dir + "/hexapod-console.out");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (std::chrono::steady_clock::now() < until) {
    std::ifstream in(url_file);
    std::string url;
    if (in && std::getline(in, url) && !url.empty()) return url;
    if (!group.running("hexapod-console")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("hexapod-console did not start (see " + so.log_dir +
                           "/hexapod-console.out)");
}

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : 0.0;
}

/// The load script's JSON line (its last line of output), or an object with "error".
nlohmann::json loadResult(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  auto j = nlohmann::json::parse(last, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return nlohmann::json{{"error", "no result from tools/console-load (see " + file + ")"}};
  return j;
}

int runRealtime(RealtimeOptions o) {
  const double seconds = o.seconds, warmup = o.warmup;
  const int domain = o.domain;
  std::string& log_dir = o.log_dir;
  const std::string& dump = o.dump;
  const bool timer_probe = !o.no_timer_probe, cpu_plan = !o.no_cpu_plan;
  if (log_dir.empty()) log_dir = "/tmp/hexapod-bench-realtime-" + std::to_string(getpid());
  std::filesystem::create_directories(log_dir);
  dds::setupLogging("hexapod-bench", log_dir, "info");
  dds::blockStopSignals();
  dds::onStopSignal([] { g_interrupted = true; });

  // Before this thread is pinned to actuator_io's CPUs: the probe measures every CPU we may use.
  const std::vector<int> machine_cpus = dds::allowedCpus();
  dds::SystemOptions so;
  so.domain_id = domain;
  so.log_dir = log_dir;
  so.clock = dds::ClockMode::RealTime;
  so.cpu_plan = cpu_plan;
  so.services = {"hexapod_sim",     "actuator_io", "controller",
                 "state_estimator", "encoder_io",  "trajectory_planner"};
  const std::string profile = dds::defaultDeployDir() + "/qos/single_host.xml";
  dds::ProcessGroup group;
  dds::startSystem(group, so);
  std::string console_url;
  if (o.console_clients > 0) console_url = startConsole(group, so);
  nlohmann::json console_load;

  dds::LoopStats stats;
  bool enabled = false;
  std::uint64_t faults = 0, seq_cycles = 0, seq_in_time = 0, stalls = 0;
  TimerFloor timer_floor;
  {
    // SCHED_FIFO like the loop services: the measuring receiver must not be the bottleneck
    // (at normal priority, next to compilers, its own receive delays dominated: hop p99 0.5 s).
    // On actuator_io's CPUs: this participant stands in for its receive of the command.
    const std::vector<int> cpus =
        cpu_plan ? dds::configuredCpus(dds::serviceConfig(so, "actuator_io")) : std::vector<int>{};
    dds::Node node(
        dds::NodeOptions{domain, profile, "hexapod.participant", "hexapod-bench", 20, cpus});
    dds::Monitor mon(node);
    if (!mon.waitReady({"hexapod_sim", "encoder_io", "state_estimator", "controller", "actuator_io",
                        "trajectory_planner"},
                       std::chrono::seconds(30)))
      throw std::runtime_error("the system did not come up within 30 s (logs in " + log_dir + ")");
    dds::Monitor::waitUntil(
        [&] {
          auto s = mon.state();
          return s && s->valid();
        },
        std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));  // discovery settles
    msg::HexapodCommand enable;
    enable.kind(msg::CMD_ENABLE);
    msg::CommandAck ack;
    const auto id = mon.send(enable);
    enabled = mon.waitAck(id, {msg::ACK_COMPLETED}, std::chrono::seconds(5), &ack) &&
              ack.result() == msg::ACK_COMPLETED;
    if (!enabled) spdlog::warn("enable was not acknowledged: measuring the loop in brake mode");
    // Above the loop (10-30) so that it measures the machine, not the loop's own work.
    std::unique_ptr<TimerProbe> probe;
    if (timer_probe)
      probe = std::make_unique<TimerProbe>(std::chrono::milliseconds(1), 90, seconds + warmup,
                                           machine_cpus);
    if (!console_url.empty()) {
      // The clients connect during the warm-up and count frames over the window.
      const std::string script = std::string(HEXAPOD_SOURCE_DIR) + "/tools/console-load";
      group.spawn("console-load",
                  {"/usr/bin/python3", script, "--url", console_url, "--clients",
                   std::to_string(o.console_clients), "--seconds", fmt::format("{}", seconds),
                   "--warmup", fmt::format("{}", warmup)},
                  log_dir + "/console-load.out");
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
    mon.resetStats();
    if (probe) probe->reset();
    mon.recordCommands(true);
    const auto t0 = std::chrono::steady_clock::now();
    double next_report = 5;
    while (!g_interrupted) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t >= seconds) break;
      if (t >= next_report) {
        const auto s = mon.loopStats();
        fmt::print(stderr,
                   "realtime: {:>4.0f} s  {:7} cycles  p50 {:>5.0f} us  p99 {:>5.0f} us  hop p50 "
                   "{:>4.0f} us\n",
                   t, static_cast<unsigned long long>(s.cycles), s.latency.p50_us, s.latency.p99_us,
                   s.raw_hop.p50_us);
        next_report += 5;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    stats = mon.loopStats();
    if (!console_url.empty()) {
      group.wait("console-load", std::chrono::seconds(30));
      console_load = loadResult(log_dir + "/console-load.out");
    }
    if (probe) {
      timer_floor = probe->finish();
      if (!timer_floor.realtime)
        spdlog::warn("timer probe: SCHED_FIFO refused, its figures include normal scheduling");
      if (!timer_floor.pinned) spdlog::warn("timer probe: a thread could not be pinned to its CPU");
    }
    const auto records = mon.commands();
    for (const auto& c : records) faults += c.force_mode ? 0 : 1;
    if (!records.empty()) {
      std::uint64_t first = records.front().source_seq, last = first,
                    prev_recv = records.front().recv_ns;
      for (const auto& c : records) {
        first = std::min(first, c.source_seq);
        last = std::max(last, c.source_seq);
        if (c.recv_ns > prev_recv + 50'000'000) ++stalls;
        prev_recv = std::max(prev_recv, c.recv_ns);
      }
      std::vector<bool> ok(last - first + 1, false);
      for (const auto& c : records)
        if (c.recv_ns >= c.source_ns && c.recv_ns - c.source_ns <= 1'000'000)
          ok[c.source_seq - first] = true;
      seq_cycles = ok.size();
      seq_in_time = static_cast<std::uint64_t>(std::count(ok.begin(), ok.end(), true));
    }
    if (!dump.empty()) {
      if (std::FILE* f = std::fopen(dump.c_str(), "w")) {
        fmt::print(f, "recv_ns,source_ns,source_seq,force,fault\n");
        for (const auto& c : records)
          fmt::print(f, "{},{},{},{},{}\n", static_cast<unsigned long long>(c.recv_ns),
                     static_cast<unsigned long long>(c.source_ns),
                     static_cast<unsigned long long>(c.source_seq), c.force_mode ? 1 : 0,
                     c.fault_code);
        std::fclose(f);
      }
    }
  }
  group.stopAll();
  const double periods = std::floor(stats.window_s * 1000.0);        // 1 kHz
  nlohmann::ordered_json by_cpu = nlohmann::ordered_json::object();  // {"0": 0.004, "1": 0.0002}
  for (const auto& [cpu, frac] : timer_floor.late_fraction_by_cpu)
    by_cpu[std::to_string(cpu)] = frac;
  const double in_time =
      stats.cycles
          ? std::min(1.0, static_cast<double>(stats.in_time) / static_cast<double>(stats.cycles))
          : 0.0;
  printResult(
      {{"cycles", stats.cycles},
       {"in_time_fraction", in_time},
       {"latency_us_p50", stats.latency.p50_us},
       {"latency_us_p99", stats.latency.p99_us},
       {"latency_us_max", stats.latency.max_us},
       {"raw_hop_us_p50", stats.raw_hop.p50_us},
       {"raw_hop_us_p99", stats.raw_hop.p99_us},
       {"commands", stats.commands},
       {"brake_commands", faults},
       {"loop_rate_hz", stats.loop_rate_hz},
       {"seconds", stats.window_s},
       {"in_time_fraction_by_seq",
        seq_cycles ? static_cast<double>(seq_in_time) / static_cast<double>(seq_cycles) : 0.0},
       {"stalls_50ms", stalls},
       {"timer_wake_us_p50", timer_floor.wake.p50_us},
       {"timer_wake_us_p99", timer_floor.wake.p99_us},
       {"timer_wake_us_max", timer_floor.wake.max_us},
       {"timer_late_fraction", timer_floor.late_fraction},
       {"in_time_fraction_of_periods",
        periods > 0 ? std::min(1.0, static_cast<double>(seq_in_time) / periods) : 0.0},
       {"timer_threads", timer_floor.threads},
       {"timer_realtime", timer_floor.realtime},
       {"cpu_plan", cpu_plan},
       {"timer_late_fraction_by_cpu", std::move(by_cpu)},
       {"console_clients", o.console_clients},
       {"console_rate_hz", number(console_load, "rate_hz")},
       {"console_frames_per_s_min", number(console_load, "frames_per_s_min")},
       {"console_frames_per_s_median", number(console_load, "frames_per_s_median")},
       {"console_lag_ms_p50", number(console_load, "lag_ms_p50")},
       {"console_lag_ms_max", number(console_load, "lag_ms_max")}});
  if (console_load.contains("error"))
    spdlog::error("console: {}", console_load["error"].get<std::string>());
  return (enabled && !g_interrupted) ? 0 : 1;
}

}  // namespace

Run addRealtime(CLI::App& bench) {
  namespace cli = hexapod::cli;
  auto o = std::make_shared<RealtimeOptions>();
  CLI::App* sub = bench.add_subcommand(
      "realtime",
      "The whole system in real time at 1 kHz as separate processes: loop timing, latency and "
      "the machine's timer floor in the same window");
  cli::addQuantity(*sub, "--seconds", o->seconds, cli::Dimension::Time,
                   "Measuring window (after --warmup)", {0, 1.0, 24 * 3600.0, "s"});
  cli::addQuantity(*sub, "--warmup", o->warmup, cli::Dimension::Time,
                   "Enabled and running before the window starts", {0, 0.0, 600.0, "s"});
  cli::addDomain(*sub, o->domain, "DDS domain id (0-232); default: 150 + pid % 50");
  sub->add_option("--log-dir", o->log_dir,
                  "Logs of every service; default: /tmp/hexapod-bench-realtime-<pid>")
      ->type_name("DIR");
  sub->add_option("--dump", o->dump, "Also write every received command's timing to FILE")
      ->type_name("FILE");
  sub->add_flag("--no-timer-probe", o->no_timer_probe,
                "No timer probe beside the loop (its floor figures are then absent)");
  sub->add_flag("--no-cpu-plan", o->no_cpu_plan, "Every service on any CPU, no idle poll");
  sub->add_option("--console", o->console_clients,
                  "Also run hexapod-console with this many WebSocket clients on its stream "
                  "(tools/console-load) through the window")
      ->check(CLI::Range(1, 64))
      ->type_name("CLIENTS");
  return [o] { return runRealtime(*o); };
}

}  // namespace hexapod::bench
