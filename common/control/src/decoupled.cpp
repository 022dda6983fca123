#include "hexapod/control/decoupled.hpp"

#include "checks.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/wrench.hpp"

#include <Eigen/LU>

namespace hexapod::control {

void validate(const DecoupledParams& p) {
  detail::requireLegs(p.sensors, "DecoupledParams.sensors");
  detail::requireLegs(p.actuators, "DecoupledParams.actuators");
  if (!(p.payload.mass >= 0) || !p.payload.com_platform.allFinite())
    throw std::invalid_argument("DecoupledParams.payload: mass (kg) >= 0 and finite COM needed");
  if (!p.gravity.allFinite()) throw std::invalid_argument("DecoupledParams.gravity not finite");
  validate(p.pid);
  if (!p.force_limit.allFinite() || (p.force_limit.array() <= 0).any())
    throw std::invalid_argument("DecoupledParams.force_limit (N) must be finite and > 0");
  detail::requirePositive(p.sensor_timeout, "DecoupledParams.sensor_timeout (s)");
  detail::requirePositive(p.setpoint_timeout, "DecoupledParams.setpoint_timeout (s)");
  detail::requirePositive(p.max_following_error, "DecoupledParams.max_following_error (m)");
  detail::requirePositive(p.nominal_dt, "DecoupledParams.nominal_dt (s)");
  if (!(p.max_condition >= 1))
    throw std::invalid_argument("DecoupledParams.max_condition must be >= 1");
  const FrictionFeedForward& f = p.friction_feed_forward;
  if (!(f.viscous >= 0) || !std::isfinite(f.viscous))
    throw std::invalid_argument(
        "DecoupledParams.friction_feed_forward.viscous (N s/m) must be finite and >= 0");
  if (!(f.coulomb >= 0) || !std::isfinite(f.coulomb))
    throw std::invalid_argument(
        "DecoupledParams.friction_feed_forward.coulomb (N) must be finite and >= 0");
  detail::requirePositive(f.coulomb_velocity,
                          "DecoupledParams.friction_feed_forward.coulomb_velocity (m/s)");
  if (!(f.reflected_mass >= 0) || !std::isfinite(f.reflected_mass))
    throw std::invalid_argument(
        "DecoupledParams.friction_feed_forward.reflected_mass (kg) must be finite and >= 0");
}

DecoupledController::DecoupledController(const DecoupledParams& params)
    : LawLifecycle(params.pid), params_(params) {
  validate(params_);
}

bool DecoupledController::feedForwardAt(const Pose& pose, Vector6d& out) const noexcept {
  return detail::gravityFeedForward(params_.gravity_feed_forward, params_.actuators, pose,
                                    params_.payload, params_.gravity, out);
}

bool DecoupledController::frictionAt(const DecoupledInput& in, Vector6d& out) const noexcept {
  const FrictionFeedForward& m = params_.friction_feed_forward;
  if (!m.enabled) {
    out.setZero();
    return true;
  }
  // The planned motion only (never the measured or actuator lengths): the twist the setpoint's
  // sensor-length rates mean at the current pose, v_a = J_a J_s^-1 ldot_s. The acceleration
  // term drops Jdot_a twist (v^2 / leg length: ~1e-4 m/s^2 at 10 mm/s, against 2e-2 planned).
  const Eigen::PartialPivLU<Matrix6d> js(lengthJacobian(params_.sensors, in.pose));
  const Matrix6d ja = lengthJacobian(params_.actuators, in.pose);
  const Vector6d v = ja * js.solve(in.desired_rates);
  const Vector6d a = ja * in.desired_acceleration;
  for (int n = 0; n < 6; ++n)
    out(n) = m.viscous * v(n) + m.coulomb * std::tanh(v(n) / m.coulomb_velocity) +
             m.reflected_mass * a(n);
  return out.allFinite();
}

FaultCode DecoupledController::check(const DecoupledInput& in) const noexcept {
  if (!std::isfinite(in.now) || !std::isfinite(in.sensor_time) ||
      !std::isfinite(in.setpoint_time) || !in.desired_lengths.allFinite() ||
      !in.desired_rates.allFinite() || !in.desired_acceleration.allFinite())
    return FaultCode::NonFiniteInput;
  if (in.now - in.sensor_time > params_.sensor_timeout) return FaultCode::StaleSensors;
  if (in.now - in.setpoint_time > params_.setpoint_timeout) return FaultCode::StaleSetpoint;
  if (!in.sensors_ok) return FaultCode::SensorStatus;
  if (!in.measured_lengths.allFinite()) return FaultCode::NonFiniteInput;
  if (!in.pose_valid) return FaultCode::InvalidPose;
  if (!detail::finitePose(in.pose)) return FaultCode::NonFiniteInput;
  if (((in.desired_lengths - in.measured_lengths).array().abs() > params_.max_following_error)
          .any())
    return FaultCode::FollowingError;
  return FaultCode::None;
}

const ActuatorCommand& DecoupledController::update(const DecoupledInput& in) noexcept {
  const FaultCode f = check(in);
  if (life_.state() != ControllerState::Enabled) {
    // Keep the hold forces current so that enabling is bumpless and Brake shares the load.
    if (f == FaultCode::None || f == FaultCode::FollowingError) {
      Vector6d ff;
      if (feedForwardAt(in.pose, ff)) hold_ = ff;
    }
    holdCommand();
    return command_;
  }
  if (f != FaultCode::None) {
    enterSafeState(f);
    return command_;
  }
  if (have_sample_ && !(in.sensor_time > last_sensor_time_)) return command_;  // no new sample

  const double dt = have_sample_ ? in.sensor_time - last_sensor_time_ : params_.nominal_dt;
  last_sensor_time_ = in.sensor_time;
  have_sample_ = true;
  error_ = in.desired_lengths - in.measured_lengths;

  if (!pid_.update(in.desired_lengths, in.measured_lengths, in.desired_rates, dt,
                   freeze_integrator_)) {
    enterSafeState(FaultCode::NonFiniteInput);
    return command_;
  }
  virtual_forces_ = pid_.output();
  if (params_.inertia_weighting || params_.inertia_feed_forward) {
    const Matrix6d M = detail::payloadMassMatrix(params_.payload, in.pose);
    if (params_.inertia_weighting) {
      // F_v = J_s^-T M J_s^-1 u
      const Eigen::PartialPivLU<Matrix6d> js(lengthJacobian(params_.sensors, in.pose));
      const Vector6d w = M * js.solve(pid_.output());
      virtual_forces_ = js.transpose().solve(w);
    }
    if (params_.inertia_feed_forward) {
      // Acceleration feed-forward as virtual forces too: J_s^T F = M a.
      const Eigen::PartialPivLU<Matrix6d> jst(lengthJacobian(params_.sensors, in.pose).transpose());
      virtual_forces_ += jst.solve(M * in.desired_acceleration);
    }
  }
  Vector6d feedback;
  if (!actuatorForcesFromVirtual(params_.actuators, params_.sensors, in.pose, virtual_forces_,
                                 feedback, params_.max_condition)) {
    enterSafeState(FaultCode::IllConditioned);
    return command_;
  }
  Vector6d ff;
  if (!feedForwardAt(in.pose, ff)) {
    enterSafeState(FaultCode::IllConditioned);
    return command_;
  }
  if (!frictionAt(in, friction_ff_)) {
    enterSafeState(FaultCode::IllConditioned);
    return command_;
  }
  Vector6d force = feedback + ff + friction_ff_;
  if (!force.allFinite()) {
    enterSafeState(FaultCode::NonFiniteOutput);
    return command_;
  }
  limited_ = detail::clampForces(force, params_.force_limit);
  freeze_integrator_ = limited_ != 0;
  feed_forward_ = ff;
  hold_ = ff;
  command_.force = force;
  command_.mode = ActuatorMode::Force;
  return command_;
}

}  // namespace hexapod::control
