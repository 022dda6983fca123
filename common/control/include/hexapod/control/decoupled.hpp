#pragma once
// The decoupled-sensor law of seed paper 000 (section 3.1, 3.4): a PID per virtual actuator
// on the sensor-length error gives virtual forces along the six sensors; the wrench
// equivalence turns them into real actuator forces at the current pose; a gravity feed-forward
// (the forces that hold the payload at that pose) is added; force limits last. Actuator
// lengths are never needed.
#include "hexapod/control/law_lifecycle.hpp"
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

namespace hexapod::control {

/// Model of the actuators' drive-train friction (and optionally their reflected mass), from
/// identification on the real actuators. Used only as a feed-forward on the PLANNED motion:
/// per actuator f = viscous v + coulomb tanh(v / coulomb_velocity) + reflected_mass a, with v,
/// a the actuator velocity / acceleration the setpoint asks for at the current pose. A wrong
/// constant only leaves the PID to correct the remainder, as it corrects all friction without it.
struct FrictionFeedForward {
  bool enabled = false;
  double viscous = 0;              ///< N s/m
  double coulomb = 0;              ///< N
  double coulomb_velocity = 1e-3;  ///< m/s, smoothing velocity of the Coulomb term (> 0)
  double reflected_mass = 0;       ///< kg, 0: no inertial term
};

/// Fixed for the life of the controller (the "model").
struct DecoupledParams {
  LegSet sensors;    ///< the six linear sensors = virtual actuators
  LegSet actuators;  ///< the six force actuators
  Payload payload;   ///< for the gravity feed-forward (moving mass incl. platform)
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.80665);  ///< m/s^2, base frame
  bool gravity_feed_forward = true;
  Pid6Params pid;  ///< error m -> virtual force N (or m/s^2 with inertia_weighting)
  /// false: the paper's law, each PID output is its virtual actuator's force. true: each PID
  /// output is an acceleration of its sensor length; the virtual forces are M_s u with
  /// M_s = J_s^-T M J_s^-1 the payload's mass seen by the virtual actuators at the current
  /// pose, so every mode of the 6-DOF payload gets the same bandwidth.
  bool inertia_weighting = false;
  /// Adds J_a^-T M a_desired (the forces accelerating the payload along the setpoint).
  bool inertia_feed_forward = true;
  /// Actuator friction feed-forward from the setpoint's sensor-length rates (off by default).
  FrictionFeedForward friction_feed_forward;
  Vector6d force_limit = Vector6d::Constant(5e4);  ///< N, |actuator force| per channel
  double sensor_timeout = 5e-3;                    ///< s, fault when now - sensor_time exceeds it
  double setpoint_timeout = 20e-3;                 ///< s, fault when now - setpoint_time exceeds it
  double max_following_error = 2e-3;  ///< m, fault when any |desired - measured| exceeds it
  double max_condition = 1e3;         ///< fault when cond(actuator Jacobian) exceeds it
  double nominal_dt = 1e-3;           ///< s, dt of the first cycle after enable
};

/// Throws std::invalid_argument naming the field.
void validate(const DecoupledParams& p);

/// One cycle's inputs. Times are seconds on one clock (the controller's).
struct DecoupledInput {
  double now = 0;                                ///< s, when update() runs
  double sensor_time = 0;                        ///< s, timestamp of the sensor sample
  Vector6d measured_lengths = Vector6d::Zero();  ///< m, sensor lengths of that sample
  bool sensors_ok = false;                       ///< every channel's status good
  Pose pose;                                     ///< FK estimate from the same sample
  bool pose_valid = false;                       ///< the estimator trusts `pose`
  double setpoint_time = 0;                      ///< s, timestamp of the setpoint
  Vector6d desired_lengths = Vector6d::Zero();   ///< m, sensor lengths of the setpoint
  Vector6d desired_rates = Vector6d::Zero();     ///< m/s, optional feed-forward (J_s * twist)
  /// [linear of the platform origin m/s^2; angular rad/s^2], base frame (retract()
  /// parameterisation), optional: the setpoint's acceleration for the inertia feed-forward.
  Vector6d desired_acceleration = Vector6d::Zero();
};

class DecoupledController : public LawLifecycle<DecoupledController> {
 public:
  explicit DecoupledController(const DecoupledParams& params);  ///< validates, may throw

  // enable(), disable(), enterSafeState(reason), clearFault(), state(), fault(), command(),
  // pid(): LawLifecycle (law_lifecycle.hpp). update() enters the safe state itself on stale /
  // invalid input and on an ill-conditioned wrench mapping.

  /// One control cycle. Allocates nothing, throws nothing. In Disabled / Fault it returns a
  /// Brake command (forces = gravity hold of the last valid pose, or zero).
  const ActuatorCommand& update(const DecoupledInput& in) noexcept;

  const Vector6d& virtualForces() const noexcept { return virtual_forces_; }  ///< N
  const Vector6d& feedForward() const noexcept { return feed_forward_; }      ///< N, gravity
  /// N, the friction feed-forward of the last cycle (zero when disabled or at rest).
  const Vector6d& frictionFeedForward() const noexcept { return friction_ff_; }
  const Vector6d& lengthError() const noexcept { return error_; }      ///< m
  std::uint8_t forceLimitedMask() const noexcept { return limited_; }  ///< bit n: clamped
  const DecoupledParams& params() const noexcept { return params_; }
  /// The gravity of the feed-forward from now on (m/s^2, base frame; e.g. from the live
  /// elevation through TelescopeFollower). A non-finite vector is ignored. Allocation-free.
  void setGravity(const Eigen::Vector3d& g) noexcept {
    if (g.allFinite()) params_.gravity = g;
  }

 private:
  friend class LawLifecycle<DecoupledController>;
  void onSafeState() noexcept {
    virtual_forces_.setZero();
    friction_ff_.setZero();
  }
  FaultCode check(const DecoupledInput& in) const noexcept;
  bool feedForwardAt(const Pose& pose, Vector6d& out) const noexcept;
  bool frictionAt(const DecoupledInput& in, Vector6d& out) const noexcept;

  DecoupledParams params_;
  Vector6d virtual_forces_ = Vector6d::Zero();
  Vector6d feed_forward_ = Vector6d::Zero();
  Vector6d friction_ff_ = Vector6d::Zero();
  Vector6d error_ = Vector6d::Zero();
  double last_sensor_time_ = 0;
  std::uint8_t limited_ = 0;
};

}  // namespace hexapod::control
