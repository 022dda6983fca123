// The scenario runners. Lockstep (sensor, actuator, fuzzed): detection counted in simulated
// steps, deterministic whatever the machine does. Real time (kill -9, SIGSTOP 100 ms): wall
// time on this process's steady clock; every assertion is one a 10-20 ms host stall cannot
// break (the figures are reported, the pass/fail asks detected / held / recorded / recovered).
#include "scenarios.hpp"

#include "../process.hpp"
#include "fuzz.hpp"
#include "measure.hpp"
#include "sim_config.hpp"
#include "system.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

namespace hexapod::bench::faults {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
Scenario make(std::string name, Kind kind, msg::SimFaultKind fault = msg::FAULT_NONE,
              double value = 0, std::string service = {}, double goal_ms = 5) {
  Scenario s;
  s.name = std::move(name);
  s.kind = kind;
  s.fault = fault;
  s.value = value;
  s.service = std::move(service);
  s.detect_goal_ms = goal_ms;
  return s;
}
}  // namespace

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = {
      make("sensor_stuck", Kind::Sensor, msg::FAULT_SENSOR_STUCK),
      make("sensor_drop", Kind::Sensor, msg::FAULT_SENSOR_DROP),
      make("sensor_jump_5um", Kind::Sensor, msg::FAULT_SENSOR_JUMP, 5e-6),
      make("sensor_jump_500um", Kind::Sensor, msg::FAULT_SENSOR_JUMP, 500e-6),
      make("sensor_noise", Kind::Sensor, msg::FAULT_SENSOR_NOISE, 1e-6, "", 100),
      make("sensor_drift", Kind::Sensor, msg::FAULT_SENSOR_DRIFT, 10e-6, "", 100),
      make("actuator_dead", Kind::Actuator, msg::FAULT_ACTUATOR_DEAD),
      // Clamped by the simulator to the actuator's force limit.
      make("actuator_saturated", Kind::Actuator, msg::FAULT_ACTUATOR_SATURATED, 1e9),
      make("actuator_partial", Kind::Actuator, msg::FAULT_ACTUATOR_PARTIAL, 0.5),
      make("kill_encoder_io", Kind::Kill, msg::FAULT_NONE, 0, "encoder_io"),
      make("kill_state_estimator", Kind::Kill, msg::FAULT_NONE, 0, "state_estimator"),
      make("kill_controller", Kind::Kill, msg::FAULT_NONE, 0, "controller"),
      make("kill_actuator_io", Kind::Kill, msg::FAULT_NONE, 0, "actuator_io"),
      make("kill_hexapod_sim", Kind::Kill, msg::FAULT_NONE, 0, "hexapod_sim"),
      make("kill_trajectory_planner", Kind::Kill, msg::FAULT_NONE, 0, "trajectory_planner"),
      make("stop_state_estimator_100ms", Kind::Stop, msg::FAULT_NONE, 0, "state_estimator"),
      make("stop_controller_100ms", Kind::Stop, msg::FAULT_NONE, 0, "controller"),
      make("stop_actuator_io_100ms", Kind::Stop, msg::FAULT_NONE, 0, "actuator_io"),
      make("fuzzed_loop_samples", Kind::Fuzz),
      make("partition_tracker_dome", Kind::External, msg::FAULT_NONE, 0, "fault-net"),
      make("loss_tracker_dome_20pct", Kind::External, msg::FAULT_NONE, 0, "fault-net"),
      make("delay_tracker_dome_20ms", Kind::External, msg::FAULT_NONE, 0, "fault-net"),
      make("recorder_disk_full", Kind::External, msg::FAULT_NONE, 0, "fault-disk", 1000),
  };
  return all;
}

nlohmann::ordered_json Result::json() const {
  return {{"name", name},
          {"detected", detected},
          {"detect_ms", detect_ms},
          {"excursion_um", excursion_um},
          {"excursion_urad", excursion_urad},
          {"held", held},
          {"recorded", recorded},
          {"recovered", recovered},
          {"clock", clock},
          {"run", run},
          {"seconds", seconds},
          {"late", late},
          {"note", note}};
}

namespace {

constexpr unsigned kChannel = 2;  // the channel every sensor / actuator fault goes to

plant::ActuatorFault actuatorFault(msg::SimFaultKind k) {
  switch (k) {
    case msg::FAULT_ACTUATOR_DEAD:
      return plant::ActuatorFault::Dead;
    case msg::FAULT_ACTUATOR_SATURATED:
      return plant::ActuatorFault::Saturated;
    case msg::FAULT_ACTUATOR_PARTIAL:
      return plant::ActuatorFault::Partial;
    default:
      return plant::ActuatorFault::None;
  }
}

// The plant the simulator of this system runs (its config file, as started).
services::HexapodSimParams simParams(const FaultSystem& sys) {
  return services::loadHexapodSimParams(dds::serviceConfig(sys.options(), "hexapod_sim"));
}

void addNote(Result& r, const std::string& s) {
  if (s.empty()) return;
  r.note += (r.note.empty() ? "" : "; ") + s;
}

// Enabled, moving, `fraction` of the planned move done: returns the planned duration (s).
double startMoving(FaultSystem& sys, const RunOptions& o, double fraction, Result& r) {
  std::string why;
  if (!sys.enable(why)) {
    // In real time a host stall before the injection (50 ms on a loaded machine) can latch a
    // service: that is not the scenario's fault, so clear it once (noted) and enable again.
    std::string again;
    if (!sys.clearAndEnable(again)) throw std::runtime_error(why + "; after a clear: " + again);
    addNote(r, "start-up: " + why + "; cleared and enabled again before the injection");
  }
  if (!sys.setSpeed(o.speed_mps))
    throw std::runtime_error(fmt::format("SET_LIMITS {} m/s refused", o.speed_mps));
  sys.observer().clear();
  const std::uint64_t seq0 = sys.observer().lastTruthSeq();
  const double planned = sys.startMove({o.move_m, 0, 0});
  if (planned < 0) throw std::runtime_error("the move was not accepted");
  sys.waitSteps(seq0, static_cast<std::uint64_t>(planned * fraction / sys.periodS()), 30);
  return planned;
}

// `measured_wall_ns`: the end of the measurement, before the clear or restart, so that what the
// recovery causes is not taken for the fault's record.
void finish(FaultSystem& sys, Result& r, std::uint64_t inject_wall_ns,
            std::uint64_t measured_wall_ns, bool recover = true) {
  std::string why;
  if (recover) {
    r.recovered = sys.recover(why);
    // A host stall over 50 ms during the recovery (common here under load) latches again: an
    // operator clears once more. The second attempt is noted; only it failing too is short.
    if (!r.recovered && r.clock == "realtime") {
      addNote(r, "first recovery attempt: " + why);
      r.recovered = sys.recover(why);
      addNote(r, r.recovered ? "recovered on the second attempt" : why);
    } else if (!r.recovered) {
      addNote(r, why);
    }
  }
  std::string what;
  r.recorded = sys.recorded(inject_wall_ns, measured_wall_ns, what);
  addNote(r, (r.recorded ? "recorded: " : "not recorded: ") + what);
}

void fromFigures(Result& r, const Figures& f) {
  r.detected = f.detected;
  r.detect_ms = f.detect_ms;
  r.excursion_um = f.excursion_um;
  r.excursion_urad = f.excursion_urad;
  r.held = f.held;
  addNote(r, f.why);
}

void runLockstepFault(const Scenario& s, const RunOptions& o, FaultSystem& sys, Result& r) {
  startMoving(sys, o, 0.3, r);
  const std::uint64_t wall = dds::wallNs(), seq = sys.observer().lastTruthSeq();
  sys.observer().inject(s.fault, kChannel, s.value);
  // Detection window 2 s of simulated time, then the 1 s hold, both in steps.
  sys.waitSteps(seq, 3300, 60);
  Injection inj;
  inj.lockstep = true;
  (s.kind == Kind::Sensor ? inj.sensor_mask : inj.actuator_mask) = 1u << kChannel;
  inj.period_s = sys.periodS();
  // A stuck reading is right until the length moves away from it (measure.hpp).
  if (s.fault == msg::FAULT_SENSOR_STUCK) inj.visible_channel = static_cast<int>(kChannel);
  const Series series = sys.observer().snapshot();
  const bool actuator = s.kind == Kind::Actuator;
  // An actuator fault's goal is the model's bound for the case measured (the 5000 kg payload
  // moves beyond 10 um before the brakes bite: docs/actuator_faults.md): `held` asks braked for
  // the hold and, below, the whole excursion within that bound.
  constexpr double kNoBound = std::numeric_limits<double>::infinity();
  Figures f = actuator ? measure(series, inj, 1.0, kNoBound, kNoBound) : measure(series, inj);
  const std::uint64_t measured = dds::wallNs();
  if (actuator && f.held) {
    const ActuatorBound b = actuatorBound(series, f, simParams(sys).plant, actuatorFault(s.fault),
                                          s.value, static_cast<int>(kChannel), sys.periodS());
    if (!b.ok) {
      f.held = false;
      addNote(r, b.why);
    } else {
      f.held = f.excursion_um <= b.bound_um && f.excursion_urad <= b.bound_urad;
      addNote(r,
              fmt::format("bound {:.1f} um / {:.1f} urad (the model's {:.1f} / {:.1f} for {:.0f} "
                          "N -> {:+.0f} N over {:.0f} ms, + the references' offset {:.1f} / "
                          "{:.1f}){}",
                          b.bound_um, b.bound_urad, b.model_um, b.model_urad, b.force_n, b.change_n,
                          b.fault_ms, b.offset_um, b.offset_urad, f.held ? "" : ": EXCEEDED"));
    }
  }
  fromFigures(r, f);
  if (inj.visible_channel >= 0 && f.detected) {
    if (f.visible_seq != 0)
      addNote(r, fmt::format("detect_ms from step {}, the first in which the stuck error ({:.2f} "
                             "um) passed the cross-check's instantaneous threshold ({:.2f} um), "
                             "{:.0f} ms after the injection; from the injection {:.0f} ms",
                             f.visible_seq, f.visible_error_um, f.visible_threshold_um,
                             f.from_injection_ms - f.detect_ms, f.from_injection_ms));
    else
      addNote(r,
              "detect_ms from the injection: the stuck error never passed the cross-check's "
              "threshold before the brake");
  }
  r.late = f.detected && f.detect_ms > s.detect_goal_ms;
  if (r.late)
    addNote(r, fmt::format("detect {:.0f} ms > goal {:.0f} ms", f.detect_ms, s.detect_goal_ms));
  sys.observer().inject(msg::FAULT_NONE, kChannel, 0);  // that channel only
  std::this_thread::sleep_for(200ms);
  finish(sys, r, wall, measured);
}

void runProcessFault(const Scenario& s, const RunOptions& o, FaultSystem& sys, Result& r) {
  r.clock = "realtime";
  startMoving(sys, o, 0.3, r);
  const std::uint64_t wall = dds::wallNs(), t0 = steadyNs();
  if (s.kind == Kind::Kill) {
    sys.group().signal(s.service, SIGKILL);
  } else {
    sys.group().signal(s.service, SIGSTOP);
    std::this_thread::sleep_for(100ms);
    sys.group().signal(s.service, SIGCONT);
  }
  std::this_thread::sleep_for(2500ms);  // detection + the 1 s hold, with room for a stall
  Injection inj;
  inj.lockstep = false;
  inj.t_ns = t0;
  inj.period_s = sys.periodS();
  const Figures f = measure(sys.observer().snapshot(), inj);
  const std::uint64_t measured = dds::wallNs();
  fromFigures(r, f);
  if (s.service == "hexapod_sim") addNote(r, "the simulator is down: no true pose, excursion 0");
  if (f.detected && f.detect_ms > s.detect_goal_ms)
    addNote(r, fmt::format("detect {:.1f} ms > goal {:.0f} ms", f.detect_ms, s.detect_goal_ms));
  if (s.kind == Kind::Kill) {
    sys.group().poll();
    sys.restart(s.service);
    std::this_thread::sleep_for(3000ms);  // its Health, discovery
  }
  finish(sys, r, wall, measured);
}

// Holding (enabled, at rest): a garbage sample that got through moves the platform, and
// nothing else does, so the reference is simply the pose when the fuzzing began. (While
// moving, the planner's own setpoints follow the garbage estimates, so the plan is no
// reference.)
void runFuzz(FaultSystem& sys, Result& r) {
  std::string why;
  if (!sys.enable(why)) throw std::runtime_error(why);
  sys.observer().clear();
  sys.waitSteps(sys.observer().lastTruthSeq(), 200, 30);
  const std::uint64_t wall = dds::wallNs(), seq = sys.observer().lastTruthSeq();
  const FuzzCounts sent = fuzzLoopTopics(sys, 1.0);
  sys.waitSteps(sys.observer().lastTruthSeq(), 500, 30);
  const Series series = sys.observer().snapshot();
  double um = 0, urad = 0;
  if (!excursionFromPose(series, seq, um, urad)) addNote(r, "no true pose during the fuzzing");
  r.excursion_um = um;
  r.excursion_urad = urad;
  const bool braked = std::any_of(series.status.begin(), series.status.end(),
                                  [&](const BrakeRec& b) { return b.seq >= seq && b.brake; });
  // None applied: the platform did not move.
  r.detected = um <= 10 && urad <= 10;
  r.held = r.detected;
  r.detect_ms = 0;
  if (braked) addNote(r, "the loop braked during the fuzzing (a garbage sample faulted it)");
  r.recovered = sys.recover(why);
  if (!r.recovered) addNote(r, why);
  // Recorded: each service's refusal count of the topic it reads (the controller: Setpoint and
  // PlatformState; actuator_io: ActuatorCommand) in the recording, from the fuzzing on (its
  // Health reports at most once a second, so the last count may come after the measurement;
  // the recovery refuses nothing). The counts are totals since start; the estimator's (it reads
  // SensorLengths, not fuzzed) is shown too.
  const RecordedRefusals n = sys.recordedRefusals(wall, std::numeric_limits<std::uint64_t>::max());
  r.recorded = n.read && n.setpoints > 0 && n.states > 0 && n.commands > 0;
  addNote(r, fmt::format("sent {} Setpoint, {} PlatformState, {} ActuatorCommand garbage samples "
                         "while holding; {}recorded refusals: controller {} setpoints, {} states; "
                         "actuator_io {} commands; state_estimator {} sensor samples",
                         sent.setpoint, sent.state, sent.command,
                         n.read ? "" : "(the recording could not be read) ", n.setpoints, n.states,
                         n.commands, n.sensor_samples));
  // Sent but not refused: applied, or lost on the way (best effort). A well-formed FORCE command
  // for the current cycle with finite forces in range from state 1 passes every content check
  // (docs/actuator_faults.md: only DDS ownership would tell it from the controller's).
  const auto unrefused = [](std::uint64_t sent_n, std::uint64_t refused) {
    return sent_n > refused ? sent_n - refused : 0;
  };
  const std::uint64_t through = unrefused(sent.setpoint, n.setpoints) +
                                unrefused(sent.state, n.states) +
                                unrefused(sent.command, n.commands);
  if (through > 0)
    addNote(r, fmt::format("not refused (applied or lost): {} setpoints, {} states, {} commands",
                           unrefused(sent.setpoint, n.setpoints), unrefused(sent.state, n.states),
                           unrefused(sent.command, n.commands)));
}

// A runnable of the inject part (network namespaces, small filesystem): its last stdout line
// is one result object.
void runExternal(const Scenario& s, const RunOptions& o, Result& r) {
  r.clock = "realtime";
  const fs::path src = fs::path(dds::defaultDeployDir()).parent_path();
  std::vector<fs::path> candidates = {src / "tools" / s.service / "run"};
  if (s.service != "fault-net") candidates.push_back(src / "tools" / "fault-net" / "run");
  fs::path runnable;
  for (const auto& c : candidates)
    if (fs::exists(c)) {
      runnable = c;
      break;
    }
  if (runnable.empty()) {
    r.note = "not run: " + candidates.front().string() + " does not exist (the inject part)";
    return;
  }
  fs::create_directories(o.dir);
  const std::string out = o.dir + "/" + s.name + ".out";
  const int rc = proc::waitFor(
      proc::spawn({runnable.string(), s.name, "--domain", std::to_string(o.domain)}, out), nullptr,
      600);
  std::ifstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.front() == '{') last = line;
  const auto j = nlohmann::json::parse(last, nullptr, false);
  if (!j.is_object()) {
    r.note = fmt::format("not run: {} exited {} without a result line (output in {})",
                         runnable.string(), rc, out);
    return;
  }
  r.run = true;
  r.detected = j.value("detected", false);
  r.held = j.value("held", false);
  r.recorded = j.value("recorded", false);
  r.recovered = j.value("recovered", false);
  r.detect_ms = j.value("detect_ms", -1.0);
  r.excursion_um = j.value("excursion_um", 0.0);
  r.excursion_urad = j.value("excursion_urad", 0.0);
  r.clock = j.value("clock", std::string("realtime"));
  r.note = j.value("note", std::string{});
  if (rc == 77) {
    r.run = false;
    addNote(r, "skipped by " + runnable.string());
  }
}

}  // namespace

Result runScenario(const Scenario& s, const RunOptions& o) {
  Result r;
  r.name = s.name;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (s.kind == Kind::External) {
      runExternal(s, o, r);
    } else {
      SystemSetup setup;
      setup.domain = o.domain;
      setup.dir = o.dir;
      setup.log_level = o.log_level;
      setup.secure = o.secure;
      setup.clock = (s.kind == Kind::Kill || s.kind == Kind::Stop) ? dds::ClockMode::RealTime
                                                                   : dds::ClockMode::Lockstep;
      FaultSystem sys(setup);
      sys.start();
      r.run = true;
      if (s.kind == Kind::Fuzz)
        runFuzz(sys, r);
      else if (s.kind == Kind::Kill || s.kind == Kind::Stop)
        runProcessFault(s, o, sys, r);
      else
        runLockstepFault(s, o, sys, r);
    }
  } catch (const std::exception& e) {
    addNote(r, std::string("error: ") + e.what() + " (logs in " + o.dir + ")");
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace hexapod::bench::faults
