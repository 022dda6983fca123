#pragma once
// The conventional baseline: a PID per actuator on the actuator length read at the motor
// (through the series compliance) against the inverse-kinematics length of the desired pose,
// giving actuator forces directly, plus the same gravity feed-forward (at the desired pose:
// a conventional system has no pose measurement). Same lifecycle and safe state as the
// decoupled law.
#include "hexapod/control/law_lifecycle.hpp"
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

namespace hexapod::control {

/// The standard compliance correction of a conventional hexapod: each actuator's length
/// target gets (f - zero_load) / nominal_stiffness added, f the modelled gravity load of the
/// leg at the desired pose (the feed-forward), so the motor position that leaves the leg at
/// its IK length under load is commanded. zero_load: the leg forces when the encoder zeros
/// were calibrated (under load); nominal_stiffness is the model's k, known to some percent.
struct ComplianceCorrection {
  bool enabled = false;
  double nominal_stiffness = 2e8;         ///< N/m
  Vector6d zero_load = Vector6d::Zero();  ///< N, leg forces at the zero calibration
};

struct ConventionalParams {
  LegSet actuators;
  Payload payload;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.80665);  ///< m/s^2, base frame
  bool gravity_feed_forward = true;
  Pid6Params pid;                                  ///< error m -> actuator force N
  bool inertia_feed_forward = true;                ///< adds J_a^-T M a_desired
  Vector6d force_limit = Vector6d::Constant(5e4);  ///< N
  double sensor_timeout = 5e-3;                    ///< s
  double setpoint_timeout = 20e-3;                 ///< s
  double max_following_error = 2e-3;               ///< m
  double nominal_dt = 1e-3;                        ///< s
  ComplianceCorrection compliance;                 ///< off by default (the plain baseline)
};

void validate(const ConventionalParams& p);

struct ConventionalInput {
  double now = 0;                             ///< s
  double sample_time = 0;                     ///< s, timestamp of motor_lengths
  Vector6d motor_lengths = Vector6d::Zero();  ///< m, actuator lengths from the motor encoders
  bool encoders_ok = false;
  double setpoint_time = 0;  ///< s
  Pose desired_pose;
  Vector6d desired_rates = Vector6d::Zero();         ///< m/s, optional (J_a * twist)
  Vector6d desired_acceleration = Vector6d::Zero();  ///< as DecoupledInput, optional
};

class ConventionalController : public LawLifecycle<ConventionalController> {
 public:
  explicit ConventionalController(const ConventionalParams& params);
  // enable(), disable(), enterSafeState(reason), clearFault(), state(), fault(), command(),
  // pid(): LawLifecycle (law_lifecycle.hpp).
  const ActuatorCommand& update(const ConventionalInput& in) noexcept;

  const Vector6d& lengthError() const noexcept { return error_; }
  const Vector6d& feedForward() const noexcept { return feed_forward_; }
  const ConventionalParams& params() const noexcept { return params_; }
  /// As DecoupledController::setGravity (the feed-forward and the compliance correction).
  void setGravity(const Eigen::Vector3d& g) noexcept {
    if (g.allFinite()) params_.gravity = g;
  }

 private:
  FaultCode check(const ConventionalInput& in) const noexcept;
  bool feedForwardAt(const Pose& pose, Vector6d& out) const noexcept;

  ConventionalParams params_;
  Vector6d feed_forward_ = Vector6d::Zero();
  Vector6d error_ = Vector6d::Zero();
  Vector6d desired_ = Vector6d::Zero();
  double last_sample_time_ = 0;
};

}  // namespace hexapod::control
