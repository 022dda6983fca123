#pragma once
// The sensor cross-check's test bench: the plant, the state estimator's FK, the cross-check and
// the deployed inertia-weighted law in a lockstep loop of 1 ms, as the services run it: sensor
// sample k is estimated and checked against the actuator feedback of step k - 1 (the feedback
// of step k arrives only after the command of step k, services/state_estimator/README.md), and
// a trip makes the pose invalid, so the law brakes.
#include "example_law.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/control/sensor_cross_check.hpp"
#include "hexapod/kinematics/example_geometry.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/trajectory/move.hpp"

#include <cmath>
#include <memory>
#include <optional>

namespace hexapod::test {

struct LoopOptions {
  double elevation = M_PI / 2;
  double sensor_noise = 5e-9;           ///< m, the geometry's sensor grade
  double systematic_half_range = 3e-6;  ///< m, the +-3 um grade
  std::uint64_t seed = 1;
  /// The deployed friction feed-forward (deploy/services/controller.pbtxt: the plant's model).
  bool friction_feed_forward = true;
  /// The Setpoint topic carries no acceleration: the controller service has no inertia
  /// feed-forward (services/controller/controller_cycle.cpp).
  bool acceleration_feed_forward = false;
  ThermalModel thermal;  ///< the plant's (none by default)
};

/// The planner's hard limits (deploy/services/trajectory_planner.pbtxt).
inline trajectory::MoveLimits plannerLimits() {
  trajectory::MoveLimits l;
  l.translation = {0.02, 0.05, 0.5};
  l.rotation = {0.005, 0.0125, 0.125};
  return l;
}

/// The deployed cross-check on the example geometry (deploy/services/state_estimator.pbtxt).
inline control::CrossCheckParams exampleCrossCheck() {
  control::CrossCheckParams p;
  p.actuators = plant::example::actuators();
  p.sensors = plant::example::sensors();
  return p;
}

class CrossCheckLoop {
 public:
  explicit CrossCheckLoop(const LoopOptions& o = {},
                          const control::CrossCheckParams& cp = exampleCrossCheck())
      : acceleration_ff_(o.acceleration_feed_forward),
        plant_(plantParams(o)),
        law_(lawParams(o)),
        estimator_(estimatorParams()),
        check_(cp) {
    law_.enable();
    goal_ = plant_.truePose();
  }

  /// A move from where the setpoint is now to `goal`, starting at the next cycle.
  void moveTo(const Pose& goal, const trajectory::MoveLimits& l = plannerLimits()) {
    move_.emplace(goal_, goal, plant::example::pivot(), l);
    move_start_ = cycle_;
    goal_ = goal;
  }
  bool moving() const { return move_ && (cycle_ - move_start_) * 1e-3 < move_->duration(); }

  void step() {
    const plant::SensorReading r = plant_.readSensors();
    std::array<int, 6> status{};
    for (int n = 0; n < 6; ++n) status[static_cast<std::size_t>(n)] = r.status[n];
    const control::PoseEstimate& e = estimator_.estimate(r.lengths, status);
    if (e.source != control::EstimateSource::None) check_.addPose(r.sequence, e.pose);
    if (last_feedback_) check_.onFeedback(*last_feedback_);
    check_.tick();
    const control::CrossCheckResult& c = check_.result();
    if (c.tripped && first_trip_ < 0) {
      first_trip_ = cycle_;
      trip_channel_ = c.channel;
    }
    if (c.state == control::CrossCheckState::Armed && !c.tripped && !c.holding) {
      for (std::size_t t = 0; t < 3; ++t) worst_ratio_[t] = std::max(worst_ratio_[t], c.ratio[t]);
      ++armed_samples_;
    }
    control::DecoupledInput in = inputFrom(r, e.pose);
    in.pose_valid = e.valid && !c.tripped;
    const double t = (cycle_ - move_start_) * 1e-3;
    if (move_) {
      const trajectory::PoseSample s = move_->sample(t);
      in.desired_lengths = legLengths(plant::example::sensors(), s.pose);
      in.desired_rates = lengthJacobian(plant::example::sensors(), s.pose) * s.velocity;
      if (acceleration_ff_) in.desired_acceleration = s.acceleration;
    } else {
      in.desired_lengths = legLengths(plant::example::sensors(), goal_);
    }
    const control::ActuatorCommand& cmd = law_.update(in);
    if (cmd.mode == control::ActuatorMode::Brake && first_brake_ < 0) first_brake_ = cycle_;
    // The feedback of this step: what the drives report as the command is applied (the
    // simulator reads positions and forces at the sample's time, sim_cycle.cpp).
    control::DriveSample fb;
    fb.seq = r.sequence;
    fb.motor_position = plant_.motorPositions();
    fb.force = plant_.driveForces();
    fb.brake = plant_.brake();
    last_feedback_ = fb;
    plant_.setBrake(cmd.mode == control::ActuatorMode::Brake);
    plant_.step(cmd.force, 1e-3);
    ++cycle_;
  }
  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) step();
  }

  plant::Plant& plant() { return plant_; }
  control::DecoupledController& law() { return law_; }
  const control::SensorCrossCheck& check() const { return check_; }
  int cycle() const { return cycle_; }
  int firstTrip() const { return first_trip_; }  ///< cycle, -1: none
  int tripChannel() const { return trip_channel_; }
  int firstBrake() const { return first_brake_; }
  /// Per test (instant, rms, bias): the largest figure / threshold where a trip was possible
  /// (armed, untripped, not holding).
  const std::array<double, 3>& worstRatio() const { return worst_ratio_; }
  long armedSamples() const { return armed_samples_; }

 private:
  static plant::PlantParams plantParams(const LoopOptions& o) {
    plant::PlantParams pp = plant::example::params();
    pp.elevation = o.elevation;
    pp.thermal = o.thermal;
    pp.sensor.noise_sigma = o.sensor_noise;
    pp.sensor.systematic_half_range = o.systematic_half_range;
    pp.sensor.seed = o.seed;
    return pp;
  }
  static control::DecoupledParams lawParams(const LoopOptions& o) {
    control::DecoupledParams p = exampleWeightedLaw();
    p.gravity = gravityAtElevation(o.elevation);
    p.friction_feed_forward.enabled = o.friction_feed_forward;
    p.friction_feed_forward.viscous = 2000;
    p.friction_feed_forward.coulomb = 100;
    p.friction_feed_forward.coulomb_velocity = 1e-3;
    return p;
  }
  static control::EstimatorParams estimatorParams() {
    control::EstimatorParams p;
    p.sensors = examples::generalSensors();
    p.workspace.home = plant::example::home();
    p.sensor_noise = 5e-9;
    p.max_residual = 1e-6;
    p.max_condition = 50;
    p.max_position_uncertainty = 1e-6;
    return p;
  }

  bool acceleration_ff_;
  plant::Plant plant_;
  control::DecoupledController law_;
  control::PoseEstimator estimator_;
  control::SensorCrossCheck check_;
  std::optional<control::DriveSample> last_feedback_;
  std::optional<trajectory::PointToPointMove> move_;
  Pose goal_;
  int cycle_ = 0, move_start_ = 0, first_trip_ = -1, trip_channel_ = 0, first_brake_ = -1;
  std::array<double, 3> worst_ratio_{};
  long armed_samples_ = 0;
};

}  // namespace hexapod::test
