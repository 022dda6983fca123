// hexapod-bench recorder: the recorder on the running system (1 kHz, real-time clock), then a
// burst.
//   hexapod-bench recorder [--seconds TIME (600s)] [--burst-seconds TIME (10s, 0s: no burst)]
//                          [--domain D (158; the burst uses D+1)] [--profile XML] [--keep]
//                          [--gettid-cache on|off (default: as deployed)]
// Load: the real system. build/bin/recorder (deploy/services/recorder.pbtxt) is started first,
// then build/bin/hexapod-run --clock realtime --hold N (every service of the closed loop as its
// own process, the loop enabled and held, hexapod-run's own monitor participant included), with
// the system's QoS file (deploy/qos/single_host.xml, or --profile). The measuring window runs
// from hexapod-run's "enable" to its summary (the hold); the recorder's CPU use is utime+stime
// from /proc/<pid>/stat over the wall time of that window (per thread too), and over its whole
// life (wait4) for reference. Afterwards the files are read back and every writer's sequence
// numbers checked: gaps = jumps between a writer's first and last recorded sample.
// head_missed = sequence numbers a writer had published before the recorder matched it (the
// loop topics are volatile: the first samples of a service that starts after the recorder went
// out before discovery completed); they are not gaps.
// Burst: one reliable keep-all writer (deploy/qos/recorder.xml replay.writer) publishing
// SensorLengths samples as fast as it can; record rate = recorded / publishing time.
// --gettid-cache: the recorder runs from a copy of its deployed config with gettid_cache set
// (for the A/B of services/recorder/README.md). The load average before and after goes with
// the figures: the machine is shared.
// Last line: {"writers", "samples", "gaps", "recorder_cpu_fraction", "burst_rate_per_s",
// "burst_lost", "gettid_cache", "loadavg_before", "loadavg_after", ...}.
// Pieces: process.hpp (child processes, /proc CPU figures), recorder_bench.hpp (the read-back
// and the burst); this file runs the system load and prints the summary.
#include "bench.hpp"
#include "hexapod/cli/app.hpp"
#include "process.hpp"
#include "recorder_bench.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace hexapod::bench {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace proc;

// The recorder's config: the deployed one, or (gettid "on"/"off") a copy in `work` with its
// relative paths made absolute and gettid_cache set.
fs::path recorderConfig(const fs::path& work, const std::string& gettid) {
  const fs::path deploy = sourceDir() / "deploy";
  if (gettid.empty()) return deploy / "services" / "recorder.pbtxt";
  std::ifstream in(deploy / "services" / "recorder.pbtxt");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.rfind("gettid_cache:", 0) == 0) continue;
    for (std::size_t at = line.find("\"../"); at != std::string::npos;
         at = line.find("\"../", at + 1))
      line.replace(at, 4, "\"" + deploy.string() + "/");
    text += line + "\n";
  }
  fs::path copy = work / "recorder.pbtxt";
  std::ofstream(copy) << text << "gettid_cache: " << (gettid == "on" ? "true" : "false") << "\n";
  return copy;
}

struct LoadResult {
  rec::Recorded rec;
  double window_s = 0, window_cpu_s = 0, life_s = 0, life_cpu_s = 0;
  int recorder_rc = -1, run_rc = -1;
  bool enabled = false;
  std::string run_summary;
  std::vector<std::pair<std::string, double>>
      threads;  // name, CPU s in the window (summed by name)
};

LoadResult runSystem(const fs::path& dir, double seconds, int domain, const std::string& profile,
                     const fs::path& config) {
  const fs::path bin = selfExe().parent_path();
  fs::create_directories(dir);
  LoadResult res;
  const auto life0 = Clock::now();
  const pid_t rec = spawn({(bin / "recorder").string(), "--config", config.string(), "--domain",
                           std::to_string(domain), "--output", (dir / "rec").string()},
                          (dir / "recorder.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  std::vector<std::string> run_cmd = {(bin / "hexapod-run").string(),
                                      "--domain",
                                      std::to_string(domain),
                                      "--clock",
                                      "realtime",
                                      "--hold",
                                      fmt::format("{}s", seconds),
                                      "--log-dir",
                                      (dir / "system").string()};
  if (!profile.empty()) run_cmd.insert(run_cmd.end(), {"--profile", profile});
  const fs::path run_out = dir / "hexapod-run.out";
  const pid_t run = spawn(run_cmd, run_out.string());

  // Window: from hexapod-run's enable (completed or not) to its summary.
  enum { kStarting, kHolding, kDone } phase = kStarting;
  Clock::time_point w0{}, w1{};
  double cpu0 = 0, cpu1 = 0;
  std::map<int, std::pair<std::string, double>> th0, th1;
  const auto give_up = Clock::now() + std::chrono::duration<double>(seconds + 120);
  while (phase != kDone) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string out = slurp(run_out);
    if (phase == kStarting && out.find("enable: ") != std::string::npos) {
      res.enabled = out.find("enable: completed") != std::string::npos;
      th0 = threadCpu(rec);
      cpu0 = cpuSeconds(rec);
      w0 = Clock::now();
      phase = kHolding;
      fmt::print("recorder bench: loop {}, holding {:.0f} s\n",
                 res.enabled ? "enabled" : "NOT enabled (brake mode)", seconds);
      std::fflush(stdout);
    }
    const bool summary = out.find("hexapod-run summary") != std::string::npos;
    if (summary || exited(run, &res.run_rc) || Clock::now() > give_up) {
      if (phase == kHolding) {
        cpu1 = cpuSeconds(rec);
        th1 = threadCpu(rec);
        w1 = Clock::now();
      }
      if (summary) res.run_summary = out.substr(out.find("hexapod-run summary"));
      phase = kDone;
    }
  }
  if (res.run_rc < 0) {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (!exited(run, &res.run_rc) && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (res.run_rc < 0) {
      ::kill(run, SIGTERM);
      res.run_rc = waitFor(run);
    }
  }
  std::this_thread::sleep_for(
      std::chrono::milliseconds(1000));  // last samples and writer removals reach the disk
  ::kill(rec, SIGTERM);
  res.recorder_rc = waitFor(rec, &res.life_cpu_s);
  res.life_s = std::chrono::duration<double>(Clock::now() - life0).count();
  if (w1 > w0) {
    res.window_s = std::chrono::duration<double>(w1 - w0).count();
    res.window_cpu_s = cpu1 - cpu0;
    std::map<std::string, double> by_name;
    for (const auto& [tid, t] : th1)
      by_name[t.first] += t.second - (th0.count(tid) ? th0[tid].second : 0.0);
    for (const auto& [name, s] : by_name) res.threads.emplace_back(name, s);
    std::sort(res.threads.begin(), res.threads.end(),
              [](auto& x, auto& y) { return x.second > y.second; });
  }
  res.rec = rec::readRecording((dir / "rec").string());
  return res;
}

struct RecorderOptions {
  double seconds = 600, burst_seconds = 10;
  int domain = 158;
  std::string profile, gettid;
  bool keep = false;
  // the burst child (this executable, started by runBurst)
  bool burst_child = false;
  std::string result;
};

int runRecorder(const RecorderOptions& o) {
  if (o.burst_child) return rec::runBurstPublisher(o.domain, o.seconds, o.result);
  const double seconds = o.seconds, burst_s = o.burst_seconds;
  const int domain = o.domain;
  const bool keep = o.keep;
  const std::string& gettid = o.gettid;
  const std::string profile = o.profile.empty() ? "" : fs::absolute(o.profile).string();
  const fs::path work =
      fs::temp_directory_path() / ("hexapod-bench-recorder-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const fs::path config = recorderConfig(work, gettid);
  const double load_before = loadAverage();

  fmt::print(
      "recorder bench: the running system (hexapod-run --clock realtime --hold {:.0f}, QoS {}) + "
      "build/bin/recorder, domain {}; files in {}\n",
      seconds, profile.empty() ? "deploy/qos/single_host.xml" : profile.c_str(), domain,
      work.c_str());
  std::fflush(stdout);
  const LoadResult L = runSystem(work / "load", seconds, domain, profile, config);
  fmt::print("{}", L.run_summary.c_str());
  std::map<std::string, std::tuple<int, std::uint64_t, std::uint64_t, std::uint64_t, bool>>
      topics;  // writers, samples, gaps, head
  for (const auto& [g, w] : L.rec.writers) {
    const auto& st = L.rec.seq.writers().at(g);
    auto& t = topics[w.topic];
    std::get<0>(t) += 1;
    std::get<1>(t) += st.received;
    std::get<2>(t) += st.gaps;
    std::get<3>(t) += st.first > 1 ? st.first - 1 : 0;
    std::get<4>(t) = std::get<4>(t) || w.reliable;
  }
  fmt::print("  {:<28} {:>7} {:>10} {:>6} {:>11} {}\n", "topic", "writers", "samples", "gaps",
             "head_missed", "writer QoS");
  for (const auto& [name, t] : topics) {
    fmt::print("  {:<28} {:7} {:10} {:6} {:11} {}\n", name.c_str(), std::get<0>(t),
               (unsigned long long)std::get<1>(t), (unsigned long long)std::get<2>(t),
               (unsigned long long)std::get<3>(t), std::get<4>(t) ? "reliable" : "best effort");
  }
  const double cpu_fraction = L.window_s > 0 ? L.window_cpu_s / L.window_s : 0.0;
  fmt::print("recorder threads, CPU in the window (% of one core):");
  for (const auto& [name, s] : L.threads) {
    if (s > 0.005 * L.window_s) fmt::print(" {} {:.1f}", name.c_str(), 100 * s / L.window_s);
  }
  fmt::print(
      "\nload: {} writers, {} samples, {} gaps ({} missing), head missed {}; recorder "
      "events: "
      "GAP {}, SAMPLE_LOST {}, DROPPED {}; read issues {}; recorder CPU {:.1f} s over {:.1f} s "
      "= {:.1f} % "
      "of one core (whole life {:.1f} s / {:.1f} s = {:.1f} %); recorder exit {}, hexapod-run exit "
      "{}\n",
      L.rec.writers.size(), (unsigned long long)L.rec.samples, (unsigned long long)L.rec.gaps,
      (unsigned long long)L.rec.missing, (unsigned long long)L.rec.head_missed,
      (unsigned long long)L.rec.ev_gap, (unsigned long long)L.rec.ev_lost,
      (unsigned long long)L.rec.ev_dropped, (unsigned long long)L.rec.read_issues, L.window_cpu_s,
      L.window_s, 100 * cpu_fraction, L.life_cpu_s, L.life_s,
      L.life_s > 0 ? 100 * L.life_cpu_s / L.life_s : 0.0, L.recorder_rc, L.run_rc);
  std::fflush(stdout);

  rec::BurstResult B;
  if (burst_s > 0) {
    B = rec::runBurst(work / "burst", burst_s, domain + 1, config);
    fmt::print(
        "burst: one reliable keep-all writer as fast as it can for {:.1f} s: {} published ({} "
        "refused), "
        "{} recorded ({:.0f} /s), lost {}, recorder CPU {:.1f} %, recorder exit {}\n",
        B.seconds, (unsigned long long)B.sent, (unsigned long long)B.failed,
        (unsigned long long)B.recorded, B.seconds > 0 ? B.recorded / B.seconds : 0.0,
        (unsigned long long)B.lost, 100 * B.cpu_fraction, B.recorder_rc);
  }
  const double load_after = loadAverage();
  if (!keep) fs::remove_all(work);
  bool loop_reliable = false;
  for (const auto& [g, w] : L.rec.writers)
    loop_reliable |= w.topic == "hexapod/SensorLengths" && w.reliable;
  printResult({{"writers", L.rec.writers.size()},
               {"samples", L.rec.samples},
               {"gaps", L.rec.gaps},
               {"missing", L.rec.missing},
               {"head_missed", L.rec.head_missed},
               {"recorder_cpu_fraction", cpu_fraction},
               {"recorder_cpu_fraction_life", L.life_s > 0 ? L.life_cpu_s / L.life_s : 0.0},
               {"burst_rate_per_s", B.seconds > 0 ? B.recorded / B.seconds : 0.0},
               {"burst_lost", B.lost},
               {"seconds", L.window_s},
               {"enabled", L.enabled},
               {"load", "system"},
               {"loop_reliable", loop_reliable},
               {"gettid_cache", gettid.empty() ? std::string("deployed") : gettid},
               {"loadavg_before", load_before},
               {"loadavg_after", load_after}});
  return (L.recorder_rc == 0 && L.enabled) ? 0 : 1;
}

}  // namespace

Run addRecorder(CLI::App& bench) {
  namespace cli = hexapod::cli;
  auto o = std::make_shared<RecorderOptions>();
  CLI::App* sub = bench.add_subcommand(
      "recorder",
      "The recorder on the running system (hexapod-run --clock realtime --hold), then a burst "
      "of one writer as fast as it can");
  cli::addQuantity(*sub, "--seconds", o->seconds, cli::Dimension::Time,
                   "How long the system holds while recorded", {0, 1e-3, 24 * 3600.0, "s"});
  cli::addQuantity(*sub, "--burst-seconds", o->burst_seconds, cli::Dimension::Time,
                   "How long the burst publishes (0s: no burst)", {0, 0.0, 3600.0, "s"});
  cli::addDomain(*sub, o->domain, "DDS domain id (0-231; the burst uses the next one)")
      ->capture_default_str()
      ->check(CLI::Range(0, 231));
  sub->add_option("--profile", o->profile,
                  "Fast DDS XML profiles file of the system; default: deploy/qos/single_host.xml")
      ->type_name("FILE");
  sub->add_flag("--keep", o->keep, "Keep the recordings and logs (default: removed)");
  sub->add_option("--gettid-cache", o->gettid,
                  "Run the recorder with its gettid cache on or off (default: as deployed)")
      ->check(CLI::IsMember({"on", "off"}))
      ->type_name("on|off");
  // The burst child's own options, for runBurst only: hidden from --help.
  sub->add_flag("--child-burst", o->burst_child, "")->group("");
  sub->add_option("--result", o->result, "")->group("");
  return [o] { return runRecorder(*o); };
}

}  // namespace hexapod::bench
