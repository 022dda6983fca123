#pragma once
// state_estimator: forward kinematics on every SensorLengths sample.
//   reads:   hexapod/SensorLengths (loop QoS; a listener hands samples to the loop thread)
//   writes:  hexapod/PlatformState (one per sensor sample, valid or not), hexapod/Health
// Tracking from the previous valid estimate; without one (start-up, after an invalid sample)
// a global solve over the workspace (absolute sensors: no homing). A pose is published as
// valid only when every channel is OK, the residual and the conditioning are within limits.
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/kinematics/forward.hpp"

#include <memory>
#include <optional>

namespace hexapod::services {

struct StateEstimatorParams {
  HexapodGeometry geometry;
  double max_residual_m = 1e-6;
  double max_condition = 100;
  double max_position_uncertainty_m = 0;
};

StateEstimatorParams loadStateEstimatorConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

/// The estimator without DDS: one sample in, one state out (unit-testable).
class Estimator {
 public:
  explicit Estimator(const StateEstimatorParams& p);
  void estimate(const msg::SensorLengths& in, msg::PlatformState& out);
  bool hasPrior() const { return prior_.has_value(); }

 private:
  StateEstimatorParams params_;
  ForwardKinematics fk_;
  std::optional<Pose> prior_;
};

class StateEstimator {
 public:
  StateEstimator(dds::Node& node, const dds::ServiceContext& ctx, const StateEstimatorParams& params);
  void run();
  void stop();

 private:
  Estimator estimator_;
  dds::ServiceHealth health_;
  dds::Mailbox<msg::SensorLengths> box_;
  std::unique_ptr<dds::Reader<msg::SensorLengths>> in_;    // input
  std::unique_ptr<dds::Writer<msg::PlatformState>> out_;   // output
  dds::StopFlag stop_;
};

}  // namespace hexapod::services
