#include "hexapod/control/conventional.hpp"

#include "checks.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>

namespace hexapod::control {

void validate(const ConventionalParams& p) {
  detail::requireLegs(p.actuators, "ConventionalParams.actuators");
  if (!(p.payload.mass >= 0) || !p.payload.com_platform.allFinite())
    throw std::invalid_argument("ConventionalParams.payload: mass (kg) >= 0 and finite COM");
  if (!p.gravity.allFinite()) throw std::invalid_argument("ConventionalParams.gravity");
  validate(p.pid);
  if (!p.force_limit.allFinite() || (p.force_limit.array() <= 0).any())
    throw std::invalid_argument("ConventionalParams.force_limit (N) must be finite and > 0");
  detail::requirePositive(p.sensor_timeout, "ConventionalParams.sensor_timeout (s)");
  detail::requirePositive(p.setpoint_timeout, "ConventionalParams.setpoint_timeout (s)");
  detail::requirePositive(p.max_following_error, "ConventionalParams.max_following_error (m)");
  detail::requirePositive(p.nominal_dt, "ConventionalParams.nominal_dt (s)");
  if (p.compliance.enabled) {
    detail::requirePositive(p.compliance.nominal_stiffness,
                            "ConventionalParams.compliance.nominal_stiffness (N/m)");
    if (!p.compliance.zero_load.allFinite())
      throw std::invalid_argument("ConventionalParams.compliance.zero_load (N) must be finite");
  }
}

ConventionalController::ConventionalController(const ConventionalParams& params)
    : LawLifecycle(params.pid), params_(params) {
  validate(params_);
}

bool ConventionalController::feedForwardAt(const Pose& pose, Vector6d& out) const noexcept {
  return detail::gravityFeedForward(params_.gravity_feed_forward, params_.actuators, pose,
                                    params_.payload, params_.gravity, out);
}

FaultCode ConventionalController::check(const ConventionalInput& in) const noexcept {
  if (!std::isfinite(in.now) || !std::isfinite(in.sample_time) ||
      !std::isfinite(in.setpoint_time) || !in.desired_rates.allFinite() ||
      !in.desired_acceleration.allFinite())
    return FaultCode::NonFiniteInput;
  if (in.now - in.sample_time > params_.sensor_timeout) return FaultCode::StaleSensors;
  if (in.now - in.setpoint_time > params_.setpoint_timeout) return FaultCode::StaleSetpoint;
  if (!in.encoders_ok) return FaultCode::SensorStatus;
  if (!in.motor_lengths.allFinite() || !detail::finitePose(in.desired_pose))
    return FaultCode::NonFiniteInput;
  return FaultCode::None;
}

const ActuatorCommand& ConventionalController::update(const ConventionalInput& in) noexcept {
  const FaultCode f = check(in);
  if (f == FaultCode::None) {
    desired_ = legLengths(params_.actuators, in.desired_pose);
    if (params_.compliance.enabled) {
      Vector6d load;
      if (detail::gravityFeedForward(true, params_.actuators, in.desired_pose, params_.payload,
                                     params_.gravity, load))
        desired_ += (load - params_.compliance.zero_load) / params_.compliance.nominal_stiffness;
    }
  }
  if (life_.state() != ControllerState::Enabled) {
    if (f == FaultCode::None) {
      Vector6d ff;
      if (feedForwardAt(in.desired_pose, ff)) hold_ = ff;
    }
    holdCommand();
    return command_;
  }
  if (f != FaultCode::None) {
    enterSafeState(f);
    return command_;
  }
  if (((desired_ - in.motor_lengths).array().abs() > params_.max_following_error).any()) {
    enterSafeState(FaultCode::FollowingError);
    return command_;
  }
  if (have_sample_ && !(in.sample_time > last_sample_time_)) return command_;
  const double dt = have_sample_ ? in.sample_time - last_sample_time_ : params_.nominal_dt;
  last_sample_time_ = in.sample_time;
  have_sample_ = true;
  error_ = desired_ - in.motor_lengths;
  if (!pid_.update(desired_, in.motor_lengths, in.desired_rates, dt, freeze_integrator_)) {
    enterSafeState(FaultCode::NonFiniteInput);
    return command_;
  }
  Vector6d ff;
  if (!feedForwardAt(in.desired_pose, ff)) {
    enterSafeState(FaultCode::IllConditioned);
    return command_;
  }
  if (params_.inertia_feed_forward) {
    const Matrix6d M = detail::payloadMassMatrix(params_.payload, in.desired_pose);
    const Eigen::PartialPivLU<Matrix6d> jat(
        lengthJacobian(params_.actuators, in.desired_pose).transpose());
    ff += jat.solve(M * in.desired_acceleration);
  }
  Vector6d force = pid_.output() + ff;
  if (!force.allFinite()) {
    enterSafeState(FaultCode::NonFiniteOutput);
    return command_;
  }
  freeze_integrator_ = detail::clampForces(force, params_.force_limit) != 0;
  feed_forward_ = ff;
  hold_ = ff;
  command_ = ActuatorCommand{force, ActuatorMode::Force};
  return command_;
}

}  // namespace hexapod::control
