#pragma once
// hexapod_sim: the simulated hardware (hexapod::plant::Plant) behind encoder_io and
// actuator_io, over the hardware topics.
//   reads:   hexapod/sim/ActuatorDrive (force demands + brake), hexapod/sim/Fault (injection),
//            hexapod/TelescopeState (elevation, temperatures; applied at the next step)
//   writes:  hexapod/sim/SensorReadings, hexapod/sim/ActuatorStatus, hexapod/sim/Truth, Health
// Clocks: real time steps at rate_hz on the wall clock with the newest drive (no drive for
// drive_timeout_ms -> brake); lockstep steps as soon as the drive answering the current
// readings (source_seq == step) arrived, re-sending the readings after lockstep_resend_ms.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/plant/plant.hpp"
#include "sim_config.hpp"
#include "sim_cycle.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace hexapod::services {

/// The log name of a fault kind ("sensor stuck", "clear", ...).
const char* faultName(msg::SimFaultKind k) noexcept;

class HexapodSim {
 public:
  HexapodSim(dds::Node& node, const dds::ServiceContext& ctx, const HexapodSimParams& params);
  void run();
  void stop();

 private:
  void publishOutputs();
  void applyFaults();
  /// One injection; throws (std::out_of_range, std::invalid_argument) naming what is wrong.
  static void applyFault(plant::Plant& plant, const msg::SimFault& f);
  void stepWith(const msg::SimActuatorDrive& d);
  void runRealTime();
  void runLockstep();

  HexapodSimParams params_;
  dds::ClockMode clock_;
  SimCycle cycle_;  // the plant and the per-step messages (run() thread)
  std::atomic<std::uint64_t> expected_step_{0};  // lockstep: the step whose drive is awaited
  dds::ServiceHealth health_;
  dds::Mailbox<msg::SimActuatorDrive> drive_box_;
  dds::Mailbox<msg::TelescopeState> telescope_box_;
  std::uint64_t telescope_seen_ = 0;
  std::mutex fault_mutex_;
  std::vector<msg::SimFault> faults_;
  std::unique_ptr<dds::Reader<msg::SimActuatorDrive>> drive_in_;       // input
  std::unique_ptr<dds::Reader<msg::SimFault>> fault_in_;               // input
  std::unique_ptr<dds::Reader<msg::TelescopeState>> telescope_in_;     // input
  std::unique_ptr<dds::Writer<msg::SimSensorReadings>> readings_out_;  // output
  std::unique_ptr<dds::Writer<msg::SimActuatorStatus>> status_out_;    // output
  std::unique_ptr<dds::Writer<msg::SimTruth>> truth_out_;              // output
  dds::StopFlag stop_;
};

}  // namespace hexapod::services
