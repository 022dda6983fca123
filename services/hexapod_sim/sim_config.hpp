#pragma once
// hexapod_sim's configuration (schema hexapod_sim.proto): the plant it simulates and its clocks.
// A library of its own so that a harness (hexapod-bench faults: the model's brake bound) reads
// the very plant the simulator runs.
#include "hexapod/dds/service.hpp"
#include "hexapod/plant/plant.hpp"
#include "sim_cycle.hpp"

#include <string>

namespace hexapod::services {

struct HexapodSimParams {
  plant::PlantParams plant;
  double rate_hz = 1000;
  double lockstep_resend_ms = 50;
  double drive_timeout_ms = 5;
  double lockstep_max_speed = 0;  ///< simulated s per wall s in lockstep; 0: unpaced
  SimEnvironment environment;     ///< telescope following, wind, probes
};

/// Loads and validates the file; throws ConfigError "<file>:<line>: <field>: <what>".
HexapodSimParams loadHexapodSimConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);
/// The same without a command line (the file's own domain, clock...).
HexapodSimParams loadHexapodSimParams(const std::string& config_file);

}  // namespace hexapod::services
