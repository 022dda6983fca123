// hexapod-bench faults [--only NAME] [--domain N] [--dir DIR] [--log-level LEVEL]
//                      [--speed V (0.5mm/s)] [--move D (1mm)] [--no-timer-probe] [--keep]
// Issue 13's fault matrix, each scenario injected into the running system (the real service
// processes and the recorder, on a private DDS domain: --domain + the scenario's index unless
// --only and --domain are both given), the platform moving when the fault comes (a --move
// along x at --speed, 30 % into it):
//   sensor_* / actuator_*   SimFault on channel 3 (index 2), lockstep
//   kill_<service>          kill -9, real time; the service is started again for the recovery
//   stop_<service>_100ms    SIGSTOP, 100 ms, SIGCONT, real time
//   fuzzed_loop_samples     garbage Setpoint / PlatformState / ActuatorCommand from a second
//                           writer for 1 s, lockstep
//   network, recorder_disk_full  the inject part's runnables (tools/fault-net/run NAME,
//                           tools/fault-disk/run NAME), their last line one result object;
//                           listed as not run when the runnable is absent
// Each measures (faults/measure.hpp has the exact definitions): detect_ms (injection -> first
// braked amplifier sample; simulated time in lockstep, wall time in real time), excursion_um /
// excursion_urad (true pose vs the plan until then, vs the pose at the safe sample after),
// held (braked and within 10 um / 10 urad for 1 s; an actuator fault: the whole excursion within
// the model's bound plant::brakeBound for the case measured), recorded (hexapod-log finds the
// fault, or for the fuzzing the services' refusal counts, in the recording), recovered (clear that
// channel / restart the process, CLEAR_FAULT, DISABLE, ENABLE, a 0.5 mm move completes). Prints a
// table, then as its last line one JSON object: scenarios, run, detected, held, recorded, recovered
// (counts), detect_ms_max, excursion_um_max, excursion_urad_max, timer_* (this machine's timer
// floor over the same run, tools/timer-probe), results [{name, detected, detect_ms, excursion_um,
// excursion_urad, held, recorded, recovered, clock, run, seconds, late, note}]. Exit 0 only when
// every scenario run was detected, held, recorded and recovered (in lockstep also within its
// detect_ms goal: key late); 77 when the one scenario of --only could not run here (ctest:
// skipped).
#include "bench.hpp"
#include "hexapod/cli/app.hpp"
#include "hexapod/cli/suggest.hpp"
#include "hexapod/dds/cpu.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/probe/timer_probe.hpp"
#include "scenarios.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

namespace hexapod::bench {

namespace {

using faults::Result;
constexpr int kExitNotRun = 77;
using faults::Scenario;

struct FaultsOptions {
  std::string only, dir, log_level = "warn";
  int domain = -1;
  bool no_timer_probe = false, keep = false, secure = false;
  double speed = 0.5e-3, move = 1e-3;
};

std::string closest(const std::string& name) {
  std::string best;
  std::size_t d = std::string::npos;
  for (const auto& s : faults::scenarios()) {
    const std::size_t e = cli::editDistance(name, s.name);
    if (e < d) {
      d = e;
      best = s.name;
    }
  }
  return best;
}

std::string mark(bool b) { return b ? "yes" : "NO"; }

void printTable(const std::vector<Result>& results) {
  fmt::print("{:<28} {:<8} {:>4} {:>10} {:>9} {:>9} {:>4} {:>4} {:>4} {:>6}\n", "scenario", "clock",
             "det", "detect_ms", "exc_um", "exc_urad", "held", "rec", "recov", "time_s");
  for (const auto& r : results) {
    if (!r.run) {
      fmt::print("{:<28} {}\n", r.name, r.note);
      continue;
    }
    fmt::print("{:<28} {:<8} {:>4} {:>10.2f} {:>9.2f} {:>9.2f} {:>4} {:>4} {:>4} {:>6.1f}\n",
               r.name, r.clock, mark(r.detected), r.detect_ms, r.excursion_um, r.excursion_urad,
               mark(r.held), mark(r.recorded), mark(r.recovered), r.seconds);
  }
  fmt::print("\nnotes:\n");
  for (const auto& r : results)
    if (!r.note.empty()) fmt::print("  {}: {}\n", r.name, r.note);
  std::fflush(stdout);
}

int runFaults(const FaultsOptions& o) {
  const auto& all = faults::scenarios();
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (o.only.empty() || all[i].name == o.only) chosen.push_back(i);
  const std::string dir =
      o.dir.empty() ? "/tmp/hexapod-bench-faults-" + std::to_string(getpid()) : o.dir;
  std::filesystem::create_directories(dir);
  dds::setupLogging("hexapod-bench", dir, o.log_level);

  std::unique_ptr<probe::TimerProbe> timer;
  if (!o.no_timer_probe)
    timer = std::make_unique<probe::TimerProbe>(std::chrono::milliseconds(1), 90,
                                                30.0 * static_cast<double>(chosen.size()),
                                                dds::allowedCpus());
  std::vector<Result> results;
  for (const std::size_t i : chosen) {
    const Scenario& s = all[i];
    faults::RunOptions ro;
    // Each scenario on its own domain (130.. by default), so a stuck one cannot disturb the next.
    ro.domain = (o.domain >= 0 && !o.only.empty())
                    ? o.domain
                    : (o.domain >= 0 ? o.domain : 130) + static_cast<int>(i);
    ro.dir = dir + "/" + s.name;
    ro.log_level = o.log_level;
    ro.speed_mps = o.speed;
    ro.move_m = o.move;
    ro.secure = o.secure;
    fmt::print(stderr, "faults: {} (domain {}) ...\n", s.name, ro.domain);
    std::filesystem::remove_all(ro.dir);  // this scenario's folder: a run's files only
    results.push_back(faults::runScenario(s, ro));
    const Result& r = results.back();
    // ~20 MB of recording each: kept for a scenario that fell short (or with --keep).
    if (r.ok() && !o.keep) std::filesystem::remove_all(ro.dir);
    fmt::print(stderr, "faults: {} {} in {:.1f} s{}\n", s.name, r.ok() ? "ok" : "SHORT", r.seconds,
               r.note.empty() ? "" : " (" + r.note + ")");
  }
  probe::TimerFloor floor;
  if (timer) floor = timer->finish();
  printTable(results);

  int run = 0, detected = 0, held = 0, recorded = 0, recovered = 0;
  double detect_max = 0, um_max = 0, urad_max = 0;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& r : results) {
    run += r.run;
    detected += r.detected;
    held += r.held;
    recorded += r.recorded;
    recovered += r.recovered;
    if (r.run) {
      detect_max = std::max(detect_max, r.detect_ms);
      um_max = std::max(um_max, r.excursion_um);
      urad_max = std::max(urad_max, r.excursion_urad);
    }
    list.push_back(r.json());
  }
  printResult({{"scenarios", results.size()},
               {"run", run},
               {"detected", detected},
               {"held", held},
               {"recorded", recorded},
               {"recovered", recovered},
               {"detect_ms_max", detect_max},
               {"excursion_um_max", um_max},
               {"excursion_urad_max", urad_max},
               {"timer_wake_us_p50", floor.wake.p50_us},
               {"timer_wake_us_p99", floor.wake.p99_us},
               {"timer_wake_us_max", floor.wake.max_us},
               {"timer_late_fraction", floor.late_fraction},
               {"timer_realtime", floor.realtime},
               {"results", std::move(list)}});
  const bool all_ok =
      std::all_of(results.begin(), results.end(), [](const Result& r) { return !r.run || r.ok(); });
  // ctest's SKIP_RETURN_CODE: the one scenario asked for could not run here.
  if (!o.only.empty() && run == 0) return kExitNotRun;
  return all_ok ? 0 : 1;
}

}  // namespace

Run addFaults(CLI::App& bench) {
  namespace cli = hexapod::cli;
  auto o = std::make_shared<FaultsOptions>();
  CLI::App* sub = bench.add_subcommand(
      "faults",
      "Issue 13's fault matrix injected into the running system: detection time, excursion, "
      "safe hold, recording, recovery per scenario");
  sub->add_option("--only", o->only, "Run one scenario (e.g. sensor_stuck)")
      ->type_name("NAME")
      ->check([](const std::string& name) -> std::string {
        for (const auto& s : faults::scenarios())
          if (s.name == name) return {};
        return "unknown scenario '" + name + "': did you mean " + closest(name) + "?";
      });
  cli::addDomain(*sub, o->domain,
                 "DDS domain id (0-232): with --only that scenario's; otherwise the first of "
                 "23 consecutive ones; default 130 + the scenario's index");
  sub->add_option("--dir", o->dir,
                  "Logs and recordings of every scenario; default /tmp/hexapod-bench-faults-<pid>")
      ->type_name("DIR");
  sub->add_option("--log-level", o->log_level, "Services' log level (default warn)")
      ->type_name("LEVEL");
  cli::addQuantity(*sub, "--speed", o->speed, cli::Dimension::Length,
                   "The move's velocity limit when the fault comes (a tracking-like rate: the "
                   "braking distance grows with it)",
                   {1, 1e-5, 0.02, "mm"});
  cli::addQuantity(*sub, "--move", o->move, cli::Dimension::Length,
                   "The move along x the fault interrupts", {0, 0.1e-3, 20e-3, "mm"});
  sub->add_flag("--no-timer-probe", o->no_timer_probe, "Leave the machine's timer floor out");
  sub->add_flag("--secure", o->secure,
                "DDS-Security: throw-away identities, commands as operator, faults as injector "
                "(the fuzz scenario's loop-topic writers are then refused)");
  sub->add_flag("--keep", o->keep,
                "Keep every scenario's logs and recording (default: only those that fell short)");
  return [o] { return runFaults(*o); };
}

}  // namespace hexapod::bench
