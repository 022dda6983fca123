#include "hexapod/plant/plant.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hexapod::plant {

namespace {

// State layout.
constexpr int kC = 0, kQ = 3, kV = 7, kW = 10, kXm = 13, kVm = 19, kFm = 25;

void requirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("PlantParams.") + name + " must be finite and > 0");
}
void requireNonNegative(double v, const char* name) {
  if (!(v >= 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("PlantParams.") + name + " must be finite and >= 0");
}

double quantise(double v, double q) { return q > 0 ? std::round(v / q) * q : v; }

}  // namespace

void validate(const PlantParams& p) {
  for (int n = 0; n < 6; ++n)
    if (!p.actuators.base[n].allFinite() || !p.actuators.platform[n].allFinite() ||
        !p.sensors.base[n].allFinite() || !p.sensors.platform[n].allFinite())
      throw std::invalid_argument("PlantParams: joint of leg " + std::to_string(n + 1) +
                                  " not finite");
  requirePositive(p.payload.mass, "payload.mass (kg)");
  if (!p.payload.com_platform.allFinite() || !p.payload.inertia_com.allFinite())
    throw std::invalid_argument("PlantParams.payload: COM / inertia not finite");
  const Eigen::LLT<Eigen::Matrix3d> llt(p.payload.inertia_com);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument(
        "PlantParams.payload.inertia_com (kg m^2) must be positive definite");
  if (!std::isfinite(p.elevation)) throw std::invalid_argument("PlantParams.elevation not finite");
  requirePositive(p.g0, "g0 (m/s^2)");
  const ActuatorParams& a = p.actuator;
  requirePositive(a.stiffness, "actuator.stiffness (N/m)");
  requireNonNegative(a.damping, "actuator.damping (N s/m)");
  requirePositive(a.reflected_mass, "actuator.reflected_mass (kg)");
  requireNonNegative(a.viscous_friction, "actuator.viscous_friction (N s/m)");
  requireNonNegative(a.coulomb_friction, "actuator.coulomb_friction (N)");
  requirePositive(a.coulomb_velocity, "actuator.coulomb_velocity (m/s)");
  requirePositive(a.force_limit, "actuator.force_limit (N)");
  requirePositive(a.servo_time_constant, "actuator.servo_time_constant (s)");
  requireNonNegative(a.encoder_resolution, "actuator.encoder_resolution (m)");
  requireNonNegative(p.sensor.resolution, "sensor.resolution (m)");
  requireNonNegative(p.sensor.noise_sigma, "sensor.noise_sigma (m)");
  requireNonNegative(p.sensor.systematic_half_range, "sensor.systematic_half_range (m)");
  requirePositive(p.substep, "substep (s)");
  // Explicit RK4 on the stiffest mode (motor mass on the spring) needs h * omega < ~2.8.
  const double omega = std::sqrt(a.stiffness / a.reflected_mass);
  if (p.substep * omega > 1.0)
    throw std::invalid_argument(
        "PlantParams.substep (s) too long for the actuator mode: "
        "substep * sqrt(stiffness / reflected_mass) = " +
        std::to_string(p.substep * omega) + " > 1");
  if (!p.initial_pose.position.allFinite() || !p.initial_pose.rotation.coeffs().allFinite())
    throw std::invalid_argument("PlantParams.initial_pose not finite");
  try {
    validate(p.thermal);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("PlantParams.thermal: ") + e.what());
  }
}

Plant::Plant(const PlantParams& params)
    : params_(params),
      gravity_(gravityAtElevation(params.elevation, params.g0)),
      elevation_(params.elevation),
      temperatures_(Temperatures::uniform(params.thermal.reference_temperature)),
      act_(params.actuators),
      sen_(params.sensors),
      rng_(params.sensor.seed) {
  validate(params_);
  home_lengths_ = legLengths(params_.actuators, params_.initial_pose);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 6; ++n) systematic_(n) = params_.sensor.systematic_half_range * u(rng_);
  reset(params_.initial_pose);
}

Pose Plant::poseOf(const State& x) const {
  Pose p;
  p.rotation = Eigen::Quaterniond(x(kQ), x(kQ + 1), x(kQ + 2), x(kQ + 3)).normalized();
  p.position = x.segment<3>(kC) - p.rotation * params_.payload.com_platform;
  return p;
}

Vector6d Plant::holdingForces(const Pose& pose) const {
  const Payload& m = params_.payload;
  Vector6d w;  // gravity wrench [force; moment about the platform origin]
  w.head<3>() = m.mass * gravity_;
  w.tail<3>() = (pose.rotation * m.com_platform).cross(m.mass * gravity_);
  const Matrix6d J = lengthJacobian(act_, pose);
  return J.transpose().partialPivLu().solve(-w);
}

void Plant::reset(const Pose& pose) {
  const Pose p = pose.canonical();
  x_.setZero();
  x_.segment<3>(kC) = p.toBase(params_.payload.com_platform);
  x_.segment<4>(kQ) << p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z();
  const Vector6d f = holdingForces(p);
  const Vector6d L = legLengths(act_, p);
  x_.segment<6>(kXm) = L + f / params_.actuator.stiffness - growth_;
  x_.segment<6>(kFm) = f;
}

void Plant::legState(const State& x, Vector6d& length, Vector6d& rate) const {
  const Pose p = poseOf(x);
  const Eigen::Vector3d c = x.segment<3>(kC), v = x.segment<3>(kV), w = x.segment<3>(kW);
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d r = p.toBase(act_.platform[n]);
    const Eigen::Vector3d lv = r - act_.base[n];
    length(n) = lv.norm();
    rate(n) = lv.dot(v + w.cross(r - c)) / length(n);
  }
}

Plant::State Plant::derivative(const State& x, const Vector6d& command) const {
  const ActuatorParams& a = params_.actuator;
  const Payload& m = params_.payload;
  const Pose p = poseOf(x);
  const Eigen::Matrix3d R = p.R();
  const Eigen::Vector3d c = x.segment<3>(kC), v = x.segment<3>(kV), w = x.segment<3>(kW);
  State dx = State::Zero();
  Eigen::Vector3d force = m.mass * gravity_ + disturbance_.head<3>();
  Eigen::Vector3d torque = disturbance_.tail<3>();  // about the COM
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d r = R * act_.platform[n] + p.position;
    const Eigen::Vector3d lv = r - act_.base[n];
    const double L = lv.norm();
    const Eigen::Vector3d u = lv / L;
    const double Ldot = u.dot(v + w.cross(r - c));
    const double xm = x(kXm + n), vm = x(kVm + n), fm = x(kFm + n);
    const double f_leg = a.stiffness * (xm + growth_(n) - L) + a.damping * (vm - Ldot);
    force += f_leg * u;
    torque += (r - c).cross(f_leg * u);
    // Servo: first-order lag towards the saturated command.
    const double cmd = std::clamp(command(n), -a.force_limit, a.force_limit);
    dx(kFm + n) = (cmd - fm) / a.servo_time_constant;
    const double drive = faultyDrive(n, fm);
    if (!brake_) {
      const double friction =
          a.viscous_friction * vm + a.coulomb_friction * std::tanh(vm / a.coulomb_velocity);
      dx(kXm + n) = vm;
      dx(kVm + n) = (drive - f_leg - friction) / a.reflected_mass;
    }
  }
  dx.segment<3>(kC) = v;
  dx.segment<3>(kV) = force / m.mass;
  const Eigen::Matrix3d Iw = R * m.inertia_com * R.transpose();
  dx.segment<3>(kW) = Iw.ldlt().solve(torque - w.cross(Iw * w));
  // q' = 0.5 [0, w] (x) q  (angular velocity in the base frame multiplies on the left)
  const double qw = x(kQ);
  const Eigen::Vector3d qv = x.segment<3>(kQ + 1);
  dx(kQ) = -0.5 * w.dot(qv);
  dx.segment<3>(kQ + 1) = 0.5 * (qw * w + w.cross(qv));
  return dx;
}

void Plant::step(const Vector6d& force_command, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return;
  const Vector6d cmd = force_command.allFinite() ? force_command : Vector6d::Zero();
  const int n = std::max(1, static_cast<int>(std::ceil(dt / params_.substep - 1e-9)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const State k1 = derivative(x_, cmd);
    const State k2 = derivative(x_ + 0.5 * h * k1, cmd);
    const State k3 = derivative(x_ + 0.5 * h * k2, cmd);
    const State k4 = derivative(x_ + h * k3, cmd);
    x_ += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
    x_.segment<4>(kQ).normalize();
  }
  time_ += dt;
}

void Plant::setElevation(double elevation) {
  if (!std::isfinite(elevation)) return;
  elevation_ = elevation;
  gravity_ = gravityAtElevation(elevation, params_.g0);
}

void Plant::setTemperatures(const Temperatures& t) {
  if (!t.actuators.allFinite() || !t.sensor_bars.allFinite() || !std::isfinite(t.structure)) return;
  temperatures_ = t;
  const ThermalModel& m = params_.thermal;
  const double ds = t.structure - m.reference_temperature;
  const double s = 1.0 + m.structure_expansion * ds;
  act_ = scaleJointRadii(params_.actuators, s, s);
  const double ms = 1.0 + m.sensor_mount_expansion * ds;
  sen_ = scaleJointRadii(params_.sensors, ms, ms);
  for (int n = 0; n < 6; ++n) {
    growth_(n) =
        m.actuator_expansion * home_lengths_(n) * (t.actuators(n) - m.reference_temperature);
    bar_scale_(n) = 1.0 - m.sensor_bar_expansion * (t.sensor_bars(n) - m.reference_temperature);
  }
}

void Plant::setDisturbance(const Vector6d& wrench) {
  disturbance_ = wrench.allFinite() ? wrench : Vector6d::Zero();
}

void Plant::setBrake(bool engaged) {
  brake_ = engaged;
  if (engaged) x_.segment<6>(kVm).setZero();
}

Pose Plant::truePose() const { return poseOf(x_); }

Vector6d Plant::trueTwist() const {
  const Pose p = poseOf(x_);
  const Eigen::Vector3d w = x_.segment<3>(kW);
  Vector6d t;
  t.head<3>() = x_.segment<3>(kV) - w.cross(p.rotation * params_.payload.com_platform);
  t.tail<3>() = w;
  return t;
}

Vector6d Plant::actuatorLengths() const { return legLengths(act_, truePose()); }

Vector6d Plant::trueSensorLengths() const { return legLengths(sen_, truePose()); }

Vector6d Plant::motorPositions() const {
  Vector6d m;
  for (int n = 0; n < 6; ++n) m(n) = quantise(x_(kXm + n), params_.actuator.encoder_resolution);
  return m;
}

Vector6d Plant::legForces() const {
  Vector6d L, Ldot;
  legState(x_, L, Ldot);
  const ActuatorParams& a = params_.actuator;
  return a.stiffness * (x_.segment<6>(kXm) + growth_ - L) + a.damping * (x_.segment<6>(kVm) - Ldot);
}

Vector6d Plant::driveForces() const {
  Vector6d d;
  for (int n = 0; n < 6; ++n) d(n) = faultyDrive(n, x_(kFm + n));
  return d;
}

double Plant::faultyDrive(int n, double drive) const {
  switch (actuator_fault_[static_cast<std::size_t>(n)]) {
    case ActuatorFault::Dead:
      return 0;
    case ActuatorFault::Saturated:
      return actuator_value_(n);
    case ActuatorFault::Partial:
      return actuator_value_(n) * drive;
    case ActuatorFault::None:
      break;
  }
  return drive;
}

double Plant::energy() const {
  const Payload& m = params_.payload;
  const Pose p = poseOf(x_);
  const Eigen::Matrix3d R = p.R();
  const Eigen::Vector3d v = x_.segment<3>(kV), w = x_.segment<3>(kW);
  double e = 0.5 * m.mass * v.squaredNorm() + 0.5 * w.dot(R * m.inertia_com * R.transpose() * w);
  e -= m.mass * gravity_.dot(x_.segment<3>(kC));
  const Vector6d L = legLengths(act_, p);
  for (int n = 0; n < 6; ++n) {
    const double s = x_(kXm + n) + growth_(n) - L(n);
    e += 0.5 * params_.actuator.stiffness * s * s;
    e += 0.5 * params_.actuator.reflected_mass * x_(kVm + n) * x_(kVm + n);
  }
  return e;
}

SensorReading Plant::readSensors() {
  SensorReading r;
  r.time = time_;
  r.sequence = ++sequence_;
  const Vector6d truth = trueSensorLengths();
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int n = 0; n < 6; ++n) {
    double v = truth(n) * bar_scale_(n) + systematic_(n);
    if (params_.sensor.noise_sigma > 0) v += params_.sensor.noise_sigma * noise(rng_);
    v = quantise(v + jump_(n), params_.sensor.resolution);
    r.status[n] = kStatusOk;
    switch (sensor_fault_[n]) {
      case SensorFault::Noise:
        v = quantise(v + noise_(n) * noise(rng_), params_.sensor.resolution);
        break;
      case SensorFault::Drift:
        v = quantise(v + drift_rate_(n) * (time_ - drift_start_(n)), params_.sensor.resolution);
        break;
      case SensorFault::Stuck:
        v = stuck_value_(n);
        break;
      case SensorFault::Dropped:
        v = std::numeric_limits<double>::quiet_NaN();
        r.status[n] = kStatusNoSignal;
        break;
      default:
        break;
    }
    r.lengths(n) = v;
  }
  return r;
}

void Plant::injectSensorFault(int channel, SensorFault fault, double value) {
  if (channel < 0 || channel > 5) throw std::out_of_range("Plant::injectSensorFault: channel");
  if (!std::isfinite(value)) throw std::invalid_argument("Plant::injectSensorFault: value");
  if (fault == SensorFault::Noise && value < 0)
    throw std::invalid_argument("Plant::injectSensorFault: noise rms must be >= 0");
  if (fault == SensorFault::Stuck) {
    const Vector6d truth = trueSensorLengths();
    stuck_value_(channel) =
        quantise(truth(channel) * bar_scale_(channel) + systematic_(channel) + jump_(channel),
                 params_.sensor.resolution);
  }
  jump_(channel) = fault == SensorFault::Jump ? value : 0.0;
  noise_(channel) = fault == SensorFault::Noise ? value : 0.0;
  drift_rate_(channel) = fault == SensorFault::Drift ? value : 0.0;
  drift_start_(channel) = time_;
  sensor_fault_[channel] = fault;
}

void Plant::injectActuatorFault(int channel, ActuatorFault fault, double value) {
  if (channel < 0 || channel > 5) throw std::out_of_range("Plant::injectActuatorFault: channel");
  if (!std::isfinite(value)) throw std::invalid_argument("Plant::injectActuatorFault: value");
  if (fault == ActuatorFault::Partial && (value < 0 || value > 1))
    throw std::invalid_argument("Plant::injectActuatorFault: partial gain must be within 0..1");
  const double limit = params_.actuator.force_limit;
  actuator_value_(channel) = fault == ActuatorFault::Saturated ? std::clamp(value, -limit, limit)
                             : fault == ActuatorFault::Partial ? value
                                                               : 0.0;
  actuator_fault_[channel] = fault;
}

void Plant::clearFaults(int channel) {
  if (channel < 0 || channel > 5) throw std::out_of_range("Plant::clearFaults: channel");
  const auto c = static_cast<std::size_t>(channel);
  sensor_fault_[c] = SensorFault::None;
  actuator_fault_[c] = ActuatorFault::None;
  jump_(channel) = noise_(channel) = drift_rate_(channel) = actuator_value_(channel) = 0;
}

void Plant::clearFaults() {
  for (int n = 0; n < 6; ++n) clearFaults(n);
}

}  // namespace hexapod::plant
