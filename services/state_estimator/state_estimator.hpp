#pragma once
// state_estimator: forward kinematics on every SensorLengths sample.
//   reads:   hexapod/SensorLengths (loop QoS; each sample is solved on the DDS listener thread:
//            a hand-over to another thread costs a wake per sample; its measured bar and mount
//            temperatures correct the readings before FK), hexapod/ActuatorFeedback
//            (the latest, for the sensor cross-check)
//   writes:  hexapod/PlatformState (one per accepted sensor sample, valid or not), hexapod/Health
// Every sample is checked first (EstimatorCycle::accept: in sequence, one writer, channels with
// status OK finite and within the sensors' range); a refused one is counted (Health text, a log
// line a second) and not solved.
// Tracking from the previous valid estimate; without one (start-up, after an invalid sample)
// a global solve over the workspace (absolute sensors: no homing). A pose is published as
// valid only when every channel is OK, the residual, the conditioning and the pose
// uncertainty are within limits: control::PoseEstimator (common/control) decides; and the
// actuators agree (control::SensorCrossCheck: motor positions less the compliance).
#include "estimator_cycle.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/control/sensor_cross_check.hpp"
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"

#include <atomic>
#include <memory>
#include <optional>
#include <string>

namespace hexapod::services {

struct StateEstimatorParams {
  std::string geometry_name;
  control::EstimatorParams estimator;                    ///< FK + trust limits (common/control)
  control::LengthLimits checks;                          ///< what every SensorLengths must pass
  std::optional<control::CrossCheckParams> cross_check;  ///< none: off
  bool thermal_correction = true;  ///< correct from the samples' measured temperatures
};

StateEstimatorParams loadStateEstimatorConfig(const dds::ServiceArgs& args,
                                              dds::ServiceContext& ctx);

class StateEstimator {
 public:
  StateEstimator(dds::Node& node, const dds::ServiceContext& ctx,
                 const StateEstimatorParams& params);
  ~StateEstimator();
  void run();  ///< watches for missing input until stop()
  void stop();

 private:
  void onSensors(const msg::SensorLengths& in, std::uint64_t writer);  ///< DDS listener thread
  void solve(const msg::SensorLengths& in);                            ///< inside gate_

  EstimatorCycle cycle_;  // the per-sample logic (inside gate_)
  dds::ServiceHealth health_;
  dds::ListenerGate gate_;  // onSensors between construction and stop()
  std::atomic<std::uint64_t> samples_{0};
  std::uint64_t reported_refusals_ = 0;  // inside gate_
  bool correcting_ = false;              // inside gate_: the last sample was corrected
  std::chrono::steady_clock::time_point last_refusal_log_{};
  dds::Mailbox<msg::ActuatorFeedback> feedback_box_;
  msg::ActuatorFeedback feedback_;  // the latest, copied out of the box per sample
  std::unique_ptr<dds::Reader<msg::ActuatorFeedback>> feedback_in_;
  std::unique_ptr<dds::Reader<msg::SensorLengths>> in_;   // input
  std::unique_ptr<dds::Writer<msg::PlatformState>> out_;  // output
  dds::StopFlag stop_;
};

}  // namespace hexapod::services
