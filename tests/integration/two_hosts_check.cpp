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

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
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
  double seconds = 5;
  bool probe = false;
};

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

/// The probe (--probe, in the tracker namespace): the Setpoint hop from the planner, arrival
/// minus publish time, over `seconds` from the first setpoint; p50 and p99 (us) to `out`.
int probe(const Args& a) {
  dds::Node node(
      dds::NodeOptions{a.domain, a.profile, "hexapod.participant", "two-hosts-probe", 20});
  // The loop's own timing seen on its host (the dome's figures add the link to every sample).
  dds::Monitor mon(node);
  std::mutex m;
  std::vector<double> us;
  us.reserve(100000);
  auto r = node.reader<msg::Setpoint>(
      dds::topic::kSetpoint, dds::qos::kMonitor,
      [&](const msg::Setpoint& s, const dds::fdds::SampleInfo&) {
        const double d = 1e-3 * static_cast<double>(static_cast<std::int64_t>(
                                    dds::wallNs() - s.header().publish_time_ns()));
        std::lock_guard<std::mutex> l(m);
        us.push_back(d);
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
  mon.resetStats();
  std::this_thread::sleep_for(std::chrono::duration<double>(a.seconds));
  const auto st = mon.loopStats();
  std::vector<double> v;
  {
    std::lock_guard<std::mutex> l(m);
    v = us;
  }
  const auto s = dds::summarize(v);
  const double in_time =
      st.latency.count ? static_cast<double>(st.in_time) / static_cast<double>(st.latency.count)
                       : 0;
  std::ofstream(a.probe_out) << s.count << " " << s.p50_us << " " << s.p99_us << " " << st.cycles
                             << " " << in_time << "\n";
  return s.count > 0 ? 0 : 1;
}

int run(const Args& a) {
  dds::Node node(
      dds::NodeOptions{a.domain, a.profile, "hexapod.participant", "two-hosts-check", 20});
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
  const std::string ctl = a.hexapodctl + " --domain " + std::to_string(a.domain) + " --profile " +
                          a.profile + " --timeout 60s ";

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
      "--out {}/setpoint_hop.txt",
      a.tracker_ns, getpid(), a.domain, a.tracker_profile, a.seconds, a.tracker_run);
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
  std::uint64_t hop_n = 0, tracker_cycles = 0;
  double hop50 = -1, hop99 = -1, tracker_in_time = -1;
  std::ifstream(a.tracker_run + "/setpoint_hop.txt") >> hop_n >> hop50 >> hop99 >> tracker_cycles >>
      tracker_in_time;
  const double in_time =
      st.latency.count ? static_cast<double>(st.in_time) / static_cast<double>(st.latency.count)
                       : 0;
  // cycles / in_time_fraction: the loop on its host (the probe), as hexapod-bench realtime
  // measures the one-host loop; the dome's view adds the link hop to every sample.
  j["cycles"] = tracker_cycles;
  j["in_time_fraction"] = std::round(tracker_in_time * 1e4) / 1e4;
  j["dome_cycles"] = st.cycles;
  j["dome_in_time_fraction"] = std::round(in_time * 1e4) / 1e4;
  j["setpoint_latency_us_p50"] = std::round(hop50);
  j["setpoint_latency_us_p99"] = std::round(hop99);
  j["recorded_samples"] = rec1 - rec0;
  j["recorder_gaps"] = gaps1 - gaps0;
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
  const std::string server = readPid(a.tracker_run, "discovery_server");
  sh("kill -STOP " + server);
  const bool failover =
      sh(fmt::format("ip netns exec {} {} --domain {} --profile {} --timeout 20s status",
                     a.tracker_ns, a.hexapodctl, a.domain, a.tracker_profile)) == 0;
  sh("kill -CONT " + server);
  check(failover,
        "with the tracker's discovery server stopped, a new tracker participant found "
        "the dome's planner");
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
  }
  if (a.domain < 0 || a.profile.empty() || a.seconds <= 0 ||
      (a.probe ? a.probe_out.empty()
               : (a.tracker_ns.empty() || a.tracker_run.empty() || a.hexapodctl.empty()))) {
    std::fprintf(stderr,
                 "usage: two_hosts_check --domain N --profile FILE --tracker-ns NS --tracker-run "
                 "DIR --tracker-profile FILE --hexapodctl EXE [--seconds S]\n"
                 "       two_hosts_check --probe --domain N --profile FILE --seconds S --out F\n");
    return 2;
  }
  try {
    return a.probe ? hexapod::probe(a) : hexapod::run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
}
