// hexapod-bench realtime [--seconds N] [--domain N] [--log-dir DIR] [--warmup S]
// Starts the whole system (real-time clock, 1 kHz) as separate processes on a private domain,
// enables the loop, holds for N seconds and measures, from a participant of its own:
//   cycles            sensor samples (SensorLengths) in the window
//   in_time_fraction  commands received within one period (1 ms) of their sensor sample / cycles
//   latency_us_*      SensorLengths source time (encoder_io read the sample) -> ActuatorCommand
//                     received here (the same hop actuator_io makes): p50, p99, max
//   raw_hop_us_*      SensorLengths publish -> received here: one Fast DDS hop, same run
// Last line: one JSON object.
#include "bench.hpp"
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/dds/signals.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace hexapod::bench {

namespace {
std::atomic<bool> g_interrupted{false};
}

int realtime(const Args& args) {
  double seconds = 60, warmup = 2;
  int domain = 100 + static_cast<int>(getpid() % 50) + 50;  // 150..199
  std::string log_dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
      return args[++i];
    };
    if (args[i] == "--seconds") seconds = std::stod(next());
    else if (args[i] == "--domain") domain = std::stoi(next());
    else if (args[i] == "--log-dir") log_dir = next();
    else if (args[i] == "--warmup") warmup = std::stod(next());
    else throw std::invalid_argument("unknown option " + args[i] + " (--seconds N --domain N --log-dir DIR --warmup S)");
  }
  if (log_dir.empty()) log_dir = "/tmp/hexapod-bench-realtime-" + std::to_string(getpid());
  std::filesystem::create_directories(log_dir);
  dds::setupLogging("hexapod-bench", log_dir, "info");
  dds::blockStopSignals();
  dds::onStopSignal([] { g_interrupted = true; });

  dds::SystemOptions so;
  so.domain_id = domain;
  so.log_dir = log_dir;
  so.clock = dds::ClockMode::RealTime;
  so.services = {"hexapod_sim", "actuator_io", "controller", "state_estimator", "encoder_io", "trajectory_planner"};
  const std::string profile = dds::defaultDeployDir() + "/qos/single_host.xml";
  dds::ProcessGroup group;
  dds::startSystem(group, so);

  dds::LoopStats stats;
  bool enabled = false;
  std::uint64_t faults = 0;
  {
    // SCHED_FIFO like the loop services: the measuring receiver must not be the bottleneck
    // (at normal priority, next to compilers, its own receive delays dominated: hop p99 0.5 s).
    dds::Node node(dds::NodeOptions{domain, profile, "hexapod.participant", "hexapod-bench", 20});
    dds::Monitor mon(node);
    if (!mon.waitReady({"hexapod_sim", "encoder_io", "state_estimator", "controller", "actuator_io", "trajectory_planner"},
                       std::chrono::seconds(30)))
      throw std::runtime_error("the system did not come up within 30 s (logs in " + log_dir + ")");
    dds::Monitor::waitUntil([&] { auto s = mon.state(); return s && s->valid(); }, std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));  // discovery settles
    msg::HexapodCommand enable;
    enable.kind(msg::CMD_ENABLE);
    msg::CommandAck ack;
    const auto id = mon.send(enable);
    enabled = mon.waitAck(id, {msg::ACK_COMPLETED}, std::chrono::seconds(5), &ack) && ack.result() == msg::ACK_COMPLETED;
    if (!enabled) spdlog::warn("enable was not acknowledged: measuring the loop in brake mode");
    std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
    mon.resetStats();
    mon.recordCommands(true);
    const auto t0 = std::chrono::steady_clock::now();
    double next_report = 5;
    while (!g_interrupted) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t >= seconds) break;
      if (t >= next_report) {
        const auto s = mon.loopStats();
        std::fprintf(stderr, "realtime: %4.0f s  %7llu cycles  p50 %5.0f us  p99 %5.0f us  hop p50 %4.0f us\n", t,
                     static_cast<unsigned long long>(s.cycles), s.latency.p50_us, s.latency.p99_us, s.raw_hop.p50_us);
        next_report += 5;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    stats = mon.loopStats();
    for (const auto& c : mon.commands()) faults += c.force_mode ? 0 : 1;
  }
  group.stopAll();
  const double in_time = stats.cycles ? std::min(1.0, static_cast<double>(stats.in_time) / static_cast<double>(stats.cycles)) : 0.0;
  std::printf(
      "{\"cycles\": %llu, \"in_time_fraction\": %.6f, \"latency_us_p50\": %.1f, \"latency_us_p99\": %.1f, "
      "\"latency_us_max\": %.1f, \"raw_hop_us_p50\": %.1f, \"raw_hop_us_p99\": %.1f, \"commands\": %llu, "
      "\"brake_commands\": %llu, \"loop_rate_hz\": %.1f, \"seconds\": %.1f}\n",
      static_cast<unsigned long long>(stats.cycles), in_time, stats.latency.p50_us, stats.latency.p99_us,
      stats.latency.max_us, stats.raw_hop.p50_us, stats.raw_hop.p99_us, static_cast<unsigned long long>(stats.commands),
      static_cast<unsigned long long>(faults), stats.loop_rate_hz, stats.window_s);
  return (enabled && !g_interrupted) ? 0 : 1;
}

}  // namespace hexapod::bench
