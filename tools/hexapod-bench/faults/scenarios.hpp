#pragma once
// hexapod-bench faults: the 23 scenarios of issue 13 and what one run of one gives.
#include <nlohmann/json.hpp>

#include <hexapod/idl/Sim.h>

#include <string>
#include <vector>

namespace hexapod::bench::faults {

enum class Kind { Sensor, Actuator, Kill, Stop, Fuzz, External };

struct Scenario {
  std::string name;
  Kind kind = Kind::Sensor;
  msg::SimFaultKind fault = msg::FAULT_NONE;  // Sensor, Actuator
  double value = 0;                           // the SimFault value (m, m/s, N, gain)
  std::string service;                        // Kill, Stop: the process; External: the runnable
  double detect_goal_ms = 5;
};

/// Every scenario, in the order.
const std::vector<Scenario>& scenarios();

struct Result {
  std::string name;
  bool run = false;  // false: not run (note says why); counts as short
  bool detected = false, held = false, recorded = false, recovered = false;
  double detect_ms = -1, excursion_um = 0, excursion_urad = 0;
  std::string clock = "lockstep";
  std::string note;
  double seconds = 0;  // wall time of the scenario
  // Lockstep detection is deterministic, so its goal is part of the verdict; a real-time
  // figure is reported against its goal in the note only (a host stall must not fail it).
  bool late = false;  // lockstep: detected after the scenario's detect_ms goal
  bool ok() const { return run && detected && held && recorded && recovered && !late; }
  nlohmann::ordered_json json() const;
};

struct RunOptions {
  int domain = 130;
  std::string dir;  // the scenario's folder
  std::string log_level = "warn";
  double speed_mps = 0.5e-3;  // the move's velocity limit when the fault comes
  double move_m = 1e-3;       // the move's length (along x)
  bool secure = false;        // DDS-Security (SystemSetup::secure)
};

/// Runs one scenario with the real processes; never throws (a failure is in the result).
Result runScenario(const Scenario& s, const RunOptions& o);

}  // namespace hexapod::bench::faults
