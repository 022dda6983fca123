#pragma once
// hexapod_sim's per-step logic without DDS: a drive in, one plant step, the readings, the
// actuator status and the truth messages out. No allocation per step
// (tests/unit/services/test_cycle_allocations.cpp). The telescope around the plant: each
// TelescopeState sample (onTelescope) sets the part temperatures and feeds the elevation, which
// the plant follows continuously between the 10-20 Hz samples (linear extrapolation over a
// short horizon, rate-limited: control::TelescopeFollower on the plant's clock; the stream
// stopping holds the last elevation); the wind wrench (from the geometry's spectrum, when
// enabled) is applied every step, faded in over its first 2 s.
#include "hexapod/control/telescope_follower.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/plant/wind.hpp"

#include <hexapod/idl/Sim.h>
#include <hexapod/idl/TelescopeState.h>

#include <cstdint>
#include <memory>
#include <optional>

namespace hexapod::services {

/// How the simulator follows the telescope (hexapod_sim.proto `telescope`, `wind`).
struct SimEnvironment {
  bool follow_telescope = true;      ///< apply TelescopeState (elevation, temperatures)
  double max_slew_rate = 0.2;        ///< rad/s, the plant's elevation rate limit
  std::optional<WindSpectrum> wind;  ///< set: the disturbance wrench on the payload
  std::uint64_t wind_seed = 1;
  std::uint64_t probe_seed = 1;  ///< the temperature probes' constant errors
};

class SimCycle {
 public:
  SimCycle(const plant::PlantParams& params, double dt,
           const SimEnvironment& env = {});  ///< validates (throws)
  /// One step of dt with the drive's forces held and its brake.
  void step(const msg::SimActuatorDrive& d);
  /// A TelescopeState sample, at the plant's current time: temperatures at once (probes
  /// reported from then on), elevation followed smoothly. Non-finite values are ignored.
  void onTelescope(const msg::TelescopeState& s);
  /// The messages of the current step, stamped `now_ns` on the wall clock.
  void fillOutputs(std::uint64_t now_ns, bool lockstep);
  // Not const: the writer stamps the publish time into them.
  msg::SimSensorReadings& readings() noexcept { return readings_; }
  msg::SimActuatorStatus& status() noexcept { return status_; }
  msg::SimTruth& truth() noexcept { return truth_; }
  std::uint64_t steps() const noexcept { return step_; }
  plant::Plant& plant() noexcept { return plant_; }  ///< fault injection, brake at start
  std::uint64_t telescopeSamples() const noexcept { return telescope_samples_; }
  const control::TelescopeFollower& elevationFollower() const noexcept { return follower_; }

 private:
  plant::Plant plant_;
  double dt_, force_limit_;
  SimEnvironment env_;
  control::TelescopeFollower follower_;
  std::unique_ptr<plant::WindGenerator> wind_;
  Vector6d bar_probe_error_ = Vector6d::Zero();
  double structure_probe_error_ = 0;
  std::uint64_t telescope_samples_ = 0;
  std::uint64_t step_ = 0;
  msg::SimSensorReadings readings_;
  msg::SimActuatorStatus status_;
  msg::SimTruth truth_;
};

}  // namespace hexapod::services
