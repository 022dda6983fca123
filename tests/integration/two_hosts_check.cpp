// The checks of the two-host site (two_hosts_site.sh runs this in the dome namespace, next to
// the dome's `hexapod-run --site deploy/site/example.pbtxt --host dome`; the tracker's runs in
// the other namespace). One participant with the dome's generated profiles, and root's tools
// for what happens to the tracker (`ip netns exec`, signals by the PIDs hexapod-run wrote):
//   1. Health of every service of both hosts arrives here (discovery across the link);
//   2. hexapodctl on the dome enables and moves the hexapod; it settles (pose error);
//   3. a steady window of --seconds: the recorder's samples and gaps, and, from a probe
//      participant in the tracker namespace (this binary with --probe: both namespaces share
//      one wall clock), the loop's figures on its host and the setpoint hop planner (dome) ->
//      tracker;
//   4. the controller killed: hexapod-run restarts it, and it stays braked under the
//      planner's enabled setpoints until DISABLE + ENABLE;
//   5. the tracker's discovery server stopped (SIGSTOP: dead to the network, not restarted): a
//      participant started then in the tracker namespace still finds the dome's planner;
//   6. a 2 s partition (iptables DROP on INPUT in both namespaces) and its healing: no tracker
//      service restarted, the platform held, the tracker's Health back here (rediscovery_ms),
//      and the hexapod commanded again.
// Exit 0 when every check holds; the last line is one JSON object (hexapod-bench two-hosts
// prints it as its own).
#include "system_fixture.hpp"

#include "hexapod/dds/cpu.hpp"
#include "hexapod/probe/timer_probe.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>

namespace hexapod {
namespace {

using namespace std::chrono_literals;
int failures = 0;
void check(bool ok, const std::string& what) {
  fmt::print(stderr, "{}: {}\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

struct Args {
  int domain = -1;
  std::string profile, tracker_ns, tracker_run, tracker_profile, hexapodctl, probe_out;
  std::string security;  ///< a secure site's identity directory: this check as operator
  double seconds = 5;
  bool probe = false;
};

/// This check's participants: plain, or on a secure site as `operator` (reads every topic).
dds::NodeOptions nodeOptions(const Args& a, const std::string& name) {
  dds::NodeOptions n{a.domain, a.profile, "hexapod.participant", name, 20};
  if (!a.security.empty()) n.security = security::identityFiles(a.security, "operator");
  return n;
}

int sh(const std::string& cmd) {
  fmt::print(stderr, "$ {}\n", cmd);
  const int st = std::system((cmd + " >&2").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

std::string readPid(const std::string& run, const std::string& name) {
  std::ifstream in(run + "/" + name + ".pid");
  std::string pid;
  in >> pid;
  return pid;
}

using test::toPose;

double poseErrorUm(const dds::Monitor& m) {
  const auto t = m.truth();
  const auto s = m.setpoint();
  if (!t || !s) return -1;
  return 1e6 * difference(toPose(t->pose()), toPose(s->pose())).head<3>().norm();
}

/// Waits for `steps` simulator steps (1 kHz; in lockstep slower than the wall clock).
void settleSteps(const dds::Monitor& m, std::uint64_t steps) {
  const auto t0 = m.truth();
  if (!t0) return;
  const auto seq0 = t0->header().source_seq();
  dds::Monitor::waitUntil(
      [&] {
        auto t = m.truth();
        return t && t->header().source_seq() > seq0 + steps;
      },
      60s);
}

bool forceWithin(const dds::Monitor& m, std::chrono::milliseconds t) {
  return dds::Monitor::waitUntil(
      [&] {
        auto c = m.command();
        return c && c->mode() == msg::ACTUATOR_FORCE;
      },
      t);
}

/// The probe (--probe, in the tracker namespace): the loop seen on its own host, as hexapod-bench
/// realtime sees the one-host loop (a SCHED_FIFO 20 participant), the Setpoint hop from the
/// planner (arrival minus publish time), and the machine's timer floor in the same window (a
/// 1 kHz SCHED_FIFO 90 thread per CPU, tools/timer-probe: both namespaces share the CPUs). Each
/// sensor sample of the window (by source_seq, the simulator's step) that was not answered by an
/// ActuatorCommand within one period is put down to the first stage of its path that was late
/// (its SensorLengths, its PlatformState, or the command itself: arrival here more than one
/// period after the sample was read), or to a simulator step that never came (skipped: the
/// simulator woke too late for it). JSON to `out`.
int runProbe(const Args& a) {
  const std::vector<int> cpus = dds::allowedCpus();
  dds::Node node(nodeOptions(a, "two-hosts-probe"));
  dds::Monitor mon(node);
  struct Arrivals {
    std::uint64_t source = 0, sensor = 0, state = 0, command = 0;
  };
  std::mutex m;
  std::vector<double> us;
  us.reserve(100000);
  std::map<std::uint64_t, Arrivals> by_seq;
  bool window = false;
  auto r = node.reader<msg::Setpoint>(
      dds::topic::kSetpoint, dds::qos::kMonitor,
      [&](const msg::Setpoint& s, const dds::fdds::SampleInfo&) {
        const double d = 1e-3 * static_cast<double>(static_cast<std::int64_t>(
                                    dds::wallNs() - s.header().publish_time_ns()));
        std::lock_guard<std::mutex> l(m);
        us.push_back(d);
      });
  auto r_sensor = node.reader<msg::SensorLengths>(
      dds::topic::kSensorLengths, dds::qos::kMonitor,
      [&](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) {
        const auto now = dds::wallNs();
        std::lock_guard<std::mutex> l(m);
        if (!window) return;
        auto& e = by_seq[s.header().source_seq()];
        e.source = s.header().source_time_ns();
        if (!e.sensor) e.sensor = now;
      });
  auto r_state = node.reader<msg::PlatformState>(
      dds::topic::kPlatformState, dds::qos::kMonitor,
      [&](const msg::PlatformState& s, const dds::fdds::SampleInfo&) {
        const auto now = dds::wallNs();
        std::lock_guard<std::mutex> l(m);
        if (!window) return;
        auto& e = by_seq[s.header().source_seq()];
        if (!e.state) e.state = now;
      });
  auto r_command = node.reader<msg::ActuatorCommand>(
      dds::topic::kActuatorCommand, dds::qos::kMonitor,
      [&](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) {
        const auto now = dds::wallNs();
        std::lock_guard<std::mutex> l(m);
        if (!window) return;
        auto& e = by_seq[c.header().source_seq()];
        if (!e.command) e.command = now;
      });
  const auto until0 = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until0) {
    {
      std::lock_guard<std::mutex> l(m);
      if (!us.empty()) {
        us.clear();
        break;
      }
    }
    std::this_thread::sleep_for(10ms);
  }
  probe::TimerProbe timer(1ms, 90, a.seconds + 1, cpus);
  std::this_thread::sleep_for(100ms);  // the timer threads started
  mon.resetStats();
  timer.reset();
  {
    std::lock_guard<std::mutex> l(m);
    us.clear();
    window = true;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(a.seconds));
  const auto st = mon.loopStats();
  std::vector<double> v;
  std::map<std::uint64_t, Arrivals> seqs;
  {
    std::lock_guard<std::mutex> l(m);
    window = false;
    v = us;
    seqs = by_seq;
  }
  const auto floor = timer.finish();
  const auto s = dds::summarize(v);
  const double in_time =
      st.latency.count ? static_cast<double>(st.in_time) / static_cast<double>(st.latency.count)
                       : 0;
  // By sensor sample: the samples between the first and the last one read here (samples seen
  // only by a late command of the window's start are left out).
  constexpr std::uint64_t kPeriodNs = 1'000'000;
  std::uint64_t first = 0, last = 0, answered = 0, skipped = 0, late_sensor = 0, late_state = 0,
                late_command = 0;
  for (const auto& [seq, e] : seqs)
    if (e.sensor) {
      if (!first) first = seq;
      last = seq;
    }
  auto late = [](std::uint64_t t, std::uint64_t src) {
    return !t || t < src || t - src > kPeriodNs;
  };
  for (std::uint64_t q = first; first && q <= last; ++q) {
    const auto it = seqs.find(q);
    if (it == seqs.end() || !it->second.sensor) {
      ++skipped;  // no SensorLengths of this step arrived: the simulator skipped it (or lost)
      continue;
    }
    const auto& e = it->second;
    if (!late(e.command, e.source))
      ++answered;
    else if (late(e.sensor, e.source))
      ++late_sensor;
    else if (late(e.state, e.source))
      ++late_state;
    else
      ++late_command;
  }
  const std::uint64_t steps = first ? last - first + 1 : 0;
  nlohmann::ordered_json j;
  j["setpoint_hops"] = s.count;
  j["setpoint_latency_us_p50"] = s.p50_us;
  j["setpoint_latency_us_p99"] = s.p99_us;
  j["cycles"] = st.cycles;
  j["in_time_fraction"] = in_time;
  j["latency_us_p50"] = st.latency.p50_us;
  j["latency_us_p99"] = st.latency.p99_us;
  j["steps"] = steps;
  j["in_time_fraction_by_seq"] =
      steps > skipped ? static_cast<double>(answered) / static_cast<double>(steps - skipped) : 0.0;
  j["skipped_steps"] = skipped;
  j["late_at_sensor"] = late_sensor;    // encoder_io's SensorLengths arrived late
  j["late_at_state"] = late_state;      // state_estimator's PlatformState arrived late
  j["late_at_command"] = late_command;  // the controller's ActuatorCommand late (or none)
  j["timer_late_fraction"] = floor.late_fraction;
  j["timer_wake_us_p99"] = floor.wake.p99_us;
  j["timer_realtime"] = floor.realtime;
  std::ofstream(a.probe_out) << j.dump() << "\n";
  return s.count > 0 ? 0 : 1;
}

int run(const Args& a) {
  dds::Node node(nodeOptions(a, "two-hosts-check"));
  dds::Monitor mon(node);
  nlohmann::ordered_json j;
  const std::vector<std::string> all = {"hexapod_sim", "encoder_io",  "state_estimator",
                                        "controller",  "actuator_io", "trajectory_planner",
                                        "recorder"};
  const auto t_ready = std::chrono::steady_clock::now();
  const bool ready = mon.waitReady(all, 60s);
  check(ready, "Health of the 7 services of both hosts received on the dome");
  if (!ready) {
    std::string got;
    for (const auto& [name, h] : mon.health()) got += " " + name;
    fmt::print(stderr, "  Health from:{}\n", got.empty() ? " (none)" : got);
    return 1;
  }
  fmt::print(stderr, "ready after {:.1f} s\n",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ready).count());
  dds::Monitor::waitUntil(
      [&] {
        auto s = mon.state();
        return s && s->valid();
      },
      20s);
  std::this_thread::sleep_for(2s);  // this participant's discovery settles (a loaded machine)
  const std::string sec_args =
      a.security.empty() ? std::string() : " --security " + a.security + " --identity tcs";
  const std::string ctl = a.hexapodctl + " --domain " + std::to_string(a.domain) + " --profile " +
                          a.profile + sec_args + " --timeout 60s ";

  // 2. hexapodctl on the dome: enable and a move sequence; a stall of this loaded 2-core VM
  // may trip a safe state (rightly): clear and try again, up to 3 times.
  bool moved = false;
  for (int attempt = 0; attempt < 3 && !moved; ++attempt) {
    sh(ctl + "clear >/dev/null 2>&1; " + ctl + "disable >/dev/null 2>&1; true");
    moved = sh(ctl + "enable") == 0 && forceWithin(mon, 5s) &&
            sh(ctl + "move x=2mm y=-1mm z=1mm rz=0.03deg") == 0 &&
            sh(ctl + "move --relative x=-1mm rx=0.01deg") == 0;
  }
  check(moved, "hexapodctl on the dome enabled the loop on the tracker and moved the hexapod");
  settleSteps(mon, 1500);
  const double err = poseErrorUm(mon);
  check(err >= 0 && err < 1.0, fmt::format("settled on the setpoint: {:.4f} um", err));
  j["pose_error_um"] = std::round(err * 1e4) / 1e4;

  // 3. The steady window, with the setpoint probe in the tracker namespace.
  const std::string probe_cmd = fmt::format(
      "ip netns exec {} /proc/{}/exe --probe --domain {} --profile {} --seconds {} "
      "--out {}/setpoint_hop.json{}",
      a.tracker_ns, getpid(), a.domain, a.tracker_profile, a.seconds, a.tracker_run,
      a.security.empty() ? std::string() : " --security " + a.security);
  std::thread prober([&] { sh(probe_cmd); });
  std::this_thread::sleep_for(2s);  // its discovery
  auto rec = [&] {
    auto h = mon.health();
    auto it = h.find("recorder");
    return it == h.end() ? std::pair<std::uint64_t, std::uint64_t>{0, 0}
                         : std::pair{it->second.cycles(), it->second.overruns()};
  };
  mon.resetStats();
  const auto [rec0, gaps0] = rec();
  std::this_thread::sleep_for(std::chrono::duration<double>(a.seconds));
  const auto [rec1, gaps1] = rec();
  const auto st = mon.loopStats();
  prober.join();
  nlohmann::json tracker;
  {
    std::ifstream in(a.tracker_run + "/setpoint_hop.json");
    std::string line;
    if (std::getline(in, line)) tracker = nlohmann::json::parse(line, nullptr, false);
    if (!tracker.is_object()) tracker = nlohmann::json::object();
  }
  auto num = [&](const char* k) {
    return tracker.contains(k) && tracker[k].is_number() ? tracker[k].get<double>() : -1.0;
  };
  const auto hop_n = static_cast<std::uint64_t>(std::max(0.0, num("setpoint_hops")));
  const double hop50 = num("setpoint_latency_us_p50"), hop99 = num("setpoint_latency_us_p99");
  const double in_time =
      st.latency.count ? static_cast<double>(st.in_time) / static_cast<double>(st.latency.count)
                       : 0;
  // cycles / in_time_fraction: the loop on its host (the probe), as hexapod-bench realtime
  // measures the one-host loop; the dome's view adds the link hop to every sample.
  j["cycles"] = static_cast<std::uint64_t>(std::max(0.0, num("cycles")));
  j["in_time_fraction"] = std::round(num("in_time_fraction") * 1e4) / 1e4;
  j["dome_cycles"] = st.cycles;
  j["dome_in_time_fraction"] = std::round(in_time * 1e4) / 1e4;
  j["setpoint_latency_us_p50"] = std::round(hop50);
  j["setpoint_latency_us_p99"] = std::round(hop99);
  j["recorded_samples"] = rec1 - rec0;
  j["recorder_gaps"] = gaps1 - gaps0;
  // The tracker's loop in detail (which stage the late samples were late at) and the machine's
  // timer floor of the same window: what hexapod-bench two-hosts prints before its JSON.
  j["tracker"] = tracker;
  check(st.cycles > 0, fmt::format("loop samples on the dome: {}", st.cycles));
  check(hop_n > 0, fmt::format("setpoint hop measured on the tracker: {} samples", hop_n));
  // The dome's own topics are ~1 kHz (Setpoint): more means the tracker's are recorded.
  check(static_cast<double>(rec1 - rec0) > 2500 * a.seconds,
        fmt::format("the dome's recorder recorded the tracker's topics: {} samples in {} s",
                    rec1 - rec0, a.seconds));

  // Clocks: every service watches its peers' heartbeats (the site's clock_offset_warn_s).
  // Both namespaces share one clock, so the figure is the latency alone: a warning here would
  // be a loaded machine's scheduling delay, noted but not failed (test_run_text checks the
  // warning itself).
  double worst_offset = 0;
  int watching = 0;
  bool warned = false;
  for (const auto& [name, h] : mon.health()) {
    if (h.peer_clock_offset_from().size() == 0) continue;
    ++watching;
    worst_offset = std::max(worst_offset, std::fabs(h.peer_clock_offset_s()));
    warned = warned || h.clock_offset_warning();
  }
  check(watching == static_cast<int>(all.size()),
        fmt::format("{} of {} services report a peer clock offset, worst {:.6f} s{}", watching,
                    all.size(), worst_offset,
                    warned ? " (a warning: latency on a loaded machine)" : ""));
  j["clock_offset_worst_s"] = worst_offset;

  // 4. The controller killed: restarted by hexapod-run, braked until a new enable edge.
  const std::string pid0 = readPid(a.tracker_run, "controller");
  sh("kill -KILL " + pid0);
  const bool restarted = dds::Monitor::waitUntil(
      [&] {
        const std::string p = readPid(a.tracker_run, "controller");
        return !p.empty() && p != pid0;
      },
      10s);
  check(restarted, "hexapod-run restarted the killed controller");
  // Its commands (stamped after the restart: the last one here is the old process's FORCE):
  // the planner may still be enabled (or in FAULT), and none may be FORCE.
  const std::uint64_t restart_ns = dds::wallNs();
  bool forced = false;
  int heard = 0;
  dds::Monitor::waitUntil(
      [&] {
        auto c = mon.command();
        if (c && c->header().publish_time_ns() > restart_ns) {
          ++heard;
          forced = forced || c->mode() == msg::ACTUATOR_FORCE;
        }
        return false;
      },
      3s);
  check(heard > 0 && !forced,
        fmt::format("the restarted controller did not resume force without an enable ({} "
                    "polls saw its commands, FORCE among them: {})",
                    heard, forced ? "yes" : "no"));
  sh(ctl + "clear >/dev/null 2>&1; " + ctl + "disable >/dev/null 2>&1; true");
  const bool reenabled = sh(ctl + "enable") == 0 && forceWithin(mon, 10s);
  check(reenabled, "DISABLE + ENABLE closed the loop again after the restart");

  // 5. The tracker's discovery server dead to the network: a new participant in the tracker
  // namespace finds the dome's planner through the dome's server.
  // A secure site runs no server (simple discovery, unicast to every host): the new participant
  // must still find the dome's planner, with nothing to stop.
  const std::string server = readPid(a.tracker_run, "discovery_server");
  if (!server.empty()) sh("kill -STOP " + server);
  const bool failover =
      sh(fmt::format("ip netns exec {} {} --domain {} --profile {}{} --timeout 20s status",
                     a.tracker_ns, a.hexapodctl, a.domain, a.tracker_profile, sec_args)) == 0;
  if (!server.empty()) sh("kill -CONT " + server);
  check(failover, server.empty()
                      ? "a new tracker participant found the dome's planner (secure site: no "
                        "discovery server to stop)"
                      : "with the tracker's discovery server stopped, a new tracker participant "
                        "found the dome's planner");
  j["discovery_failover_ok"] = failover;

  // 6. A 2 s partition and its healing.
  std::vector<std::string> tracker_pids;
  for (const char* s :
       {"hexapod_sim", "encoder_io", "state_estimator", "controller", "actuator_io"})
    tracker_pids.push_back(readPid(a.tracker_run, s));
  const auto truth0 = mon.truth();
  // On INPUT (a DROP on OUTPUT fails sendto() with EPERM instead of losing the packet,
  // docs/faults.md), on the veth only: each host's own traffic goes on.
  sh(fmt::format("ip netns exec {} iptables -I INPUT -i hxst0 -j DROP", a.tracker_ns));
  sh("iptables -I INPUT -i hxsd0 -j DROP");
  std::this_thread::sleep_for(2s);
  sh(fmt::format("ip netns exec {} iptables -D INPUT -i hxst0 -j DROP", a.tracker_ns));
  sh("iptables -D INPUT -i hxsd0 -j DROP");
  const auto t_heal = std::chrono::steady_clock::now();
  const std::uint64_t heal_wall = dds::wallNs();
  auto controllerHealthAfter = [&] {
    auto h = mon.health();
    auto it = h.find("controller");
    return it != h.end() && it->second.publish_time_ns() > heal_wall;
  };
  const bool back = dds::Monitor::waitUntil(controllerHealthAfter, 10s);
  const double rediscovery_ms =
      back ? 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_heal).count()
           : -1;
  check(back, fmt::format("the dome sees the tracker's Health again {:.0f} ms after the heal",
                          rediscovery_ms));
  j["rediscovery_ms"] = std::round(rediscovery_ms);
  bool same = true;
  for (std::size_t i = 0; i < tracker_pids.size(); ++i)
    same = same && readPid(a.tracker_run, all[i]) == tracker_pids[i];
  std::this_thread::sleep_for(200ms);
  const auto truth1 = mon.truth();
  double excursion_um = -1;
  if (truth0 && truth1)
    excursion_um =
        1e6 * difference(toPose(truth1->pose()), toPose(truth0->pose())).head<3>().norm();
  const bool held = same && excursion_um >= 0 && excursion_um < 50;
  check(held, fmt::format("the loop held through the partition: no tracker service restarted "
                          "({}), the platform moved {:.2f} um",
                          same ? "none" : "some did", excursion_um));
  j["partition_hold"] = held;
  j["partition_excursion_um"] = std::round(excursion_um * 100) / 100;
  bool commanded = false;
  for (int attempt = 0; attempt < 3 && !commanded; ++attempt) {
    sh(ctl + "clear >/dev/null 2>&1; " + ctl + "disable >/dev/null 2>&1; true");
    commanded = sh(ctl + "enable") == 0 && forceWithin(mon, 5s) && sh(ctl + "home") == 0;
  }
  check(commanded, "after the heal the dome commands the tracker again (enable, home)");
  sh(ctl + "disable >/dev/null 2>&1; true");
  j["failures"] = failures;
  fmt::print("{}\n", j.dump());
  return failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace hexapod

int main(int argc, char** argv) {
  hexapod::Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (k == "--probe")
      a.probe = true;
    else if (k == "--domain")
      a.domain = std::atoi(next().c_str());
    else if (k == "--profile")
      a.profile = next();
    else if (k == "--tracker-ns")
      a.tracker_ns = next();
    else if (k == "--tracker-run")
      a.tracker_run = next();
    else if (k == "--tracker-profile")
      a.tracker_profile = next();
    else if (k == "--hexapodctl")
      a.hexapodctl = next();
    else if (k == "--seconds")
      a.seconds = std::atof(next().c_str());
    else if (k == "--out")
      a.probe_out = next();
    else if (k == "--security")
      a.security = next();
  }
  if (a.domain < 0 || a.profile.empty() || a.seconds <= 0 ||
      (a.probe ? a.probe_out.empty()
               : (a.tracker_ns.empty() || a.tracker_run.empty() || a.hexapodctl.empty()))) {
    std::fprintf(stderr,
                 "usage: two_hosts_check --domain N --profile FILE --tracker-ns NS --tracker-run "
                 "DIR --tracker-profile FILE --hexapodctl EXE [--seconds S] [--security DIR]\n"
                 "       two_hosts_check --probe --domain N --profile FILE --seconds S --out F "
                 "[--security DIR]\n");
    return 2;
  }
  try {
    return a.probe ? hexapod::runProbe(a) : hexapod::run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
}
