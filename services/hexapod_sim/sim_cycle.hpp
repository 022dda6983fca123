#pragma once
// hexapod_sim's per-step logic without DDS: a drive in, one plant step, the readings, the
// actuator status and the truth messages out. No allocation per step
// (tests/unit/services/test_cycle_allocations.cpp).
#include "hexapod/plant/plant.hpp"

#include <hexapod/idl/Sim.h>

#include <cstdint>

namespace hexapod::services {

class SimCycle {
 public:
  SimCycle(const plant::PlantParams& params, double dt);  ///< validates (throws)
  /// One step of dt with the drive's forces held and its brake.
  void step(const msg::SimActuatorDrive& d);
  /// The messages of the current step, stamped `now_ns` on the wall clock.
  void fillOutputs(std::uint64_t now_ns, bool lockstep);
  // Not const: the writer stamps the publish time into them.
  msg::SimSensorReadings& readings() noexcept { return readings_; }
  msg::SimActuatorStatus& status() noexcept { return status_; }
  msg::SimTruth& truth() noexcept { return truth_; }
  std::uint64_t steps() const noexcept { return step_; }
  plant::Plant& plant() noexcept { return plant_; }  ///< fault injection, brake at start

 private:
  plant::Plant plant_;
  double dt_, force_limit_;
  std::uint64_t step_ = 0;
  msg::SimSensorReadings readings_;
  msg::SimActuatorStatus status_;
  msg::SimTruth truth_;
};

}  // namespace hexapod::services
