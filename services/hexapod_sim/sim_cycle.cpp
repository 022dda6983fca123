#include "sim_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace hexapod::services {

namespace {

control::TelescopeFollowerParams followerParams(const plant::PlantParams& p,
                                                const SimEnvironment& e) {
  control::TelescopeFollowerParams f;
  f.initial_elevation = p.elevation;
  f.max_rate = e.max_slew_rate;
  f.g0 = p.g0;
  return f;
}

bool finite6(const std::array<double, 6>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

SimCycle::SimCycle(const plant::PlantParams& params, double dt, const SimEnvironment& env)
    : plant_(params),
      dt_(dt),
      force_limit_(params.actuator.force_limit),
      env_(env),
      follower_(followerParams(params, env)) {
  if (env.wind && env.wind->enabled())
    wind_ = std::make_unique<plant::WindGenerator>(*env.wind, env.wind_seed);
  // One probe per sensor bar and one at the sensor mounts, each with a constant error within
  // +-thermal.temperature_error (the "measured to 0.1 K" of the geometry file).
  std::mt19937_64 rng(env.probe_seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double e = params.thermal.temperature_error;
  for (int n = 0; n < 6; ++n) bar_probe_error_(n) = e * u(rng);
  structure_probe_error_ = e * u(rng);
}

void SimCycle::onTelescope(const msg::TelescopeState& s) {
  if (!env_.follow_telescope) return;
  follower_.onSample(s.elevation_rad(), plant_.time());
  const double ts = s.structure_temperature_k();
  if (!std::isfinite(ts) || !(ts > 0)) return;
  Temperatures t = Temperatures::uniform(ts);
  if (s.has_part_temperatures() && finite6(s.actuator_temperature_k()) &&
      finite6(s.sensor_bar_temperature_k())) {
    for (int n = 0; n < 6; ++n) {
      t.actuators(n) = s.actuator_temperature_k()[n];
      t.sensor_bars(n) = s.sensor_bar_temperature_k()[n];
    }
  }
  plant_.setTemperatures(t);
  ++telescope_samples_;
}

void SimCycle::step(const msg::SimActuatorDrive& d) {
  if (d.brake() != plant_.brake()) plant_.setBrake(d.brake());
  if (env_.follow_telescope && follower_.received())
    plant_.setElevation(follower_.update(plant_.time()));
  if (wind_) {
    const double t = plant_.time();
    const double s = std::clamp(t / 2.0, 0.0, 1.0);
    plant_.setDisturbance(s * s * (3 - 2 * s) * wind_->wrench(t));  // faded in (C1)
  }
  Vector6d f;
  for (int n = 0; n < 6; ++n) f(n) = d.force_n()[n];
  plant_.step(f, dt_);
  ++step_;
}

void SimCycle::fillOutputs(std::uint64_t now, bool lockstep) {
  const auto r = plant_.readSensors();
  readings_.header().source_seq(step_);
  readings_.header().source_time_ns(now);
  readings_.sim_time_ns(static_cast<std::uint64_t>(std::llround(plant_.time() * 1e9)));
  readings_.lockstep(lockstep);
  for (int n = 0; n < 6; ++n) {
    readings_.length_m()[n] = r.lengths(n);
    readings_.status_bits()[n] = r.status[static_cast<std::size_t>(n)];
  }
  // The probes exist in the model once the telescope gives temperatures.
  const Temperatures& temp = plant_.temperatures();
  readings_.temperatures_measured(telescope_samples_ > 0);
  for (int n = 0; n < 6; ++n)
    readings_.bar_temperature_k()[n] = temp.sensor_bars(n) + bar_probe_error_(n);
  readings_.structure_temperature_k(temp.structure + structure_probe_error_);

  const Vector6d fd = plant_.driveForces(), xm = plant_.motorPositions();
  status_.header().source_seq(step_);
  status_.header().source_time_ns(now);
  for (int n = 0; n < 6; ++n) {
    status_.force_n()[n] = fd(n);
    status_.motor_position_m()[n] = xm(n);
    status_.saturated()[n] = std::abs(fd(n)) >= force_limit_ * (1 - 1e-9);
  }
  status_.brake_engaged(plant_.brake());

  const Pose p = plant_.truePose();
  const Vector6d ls = plant_.trueSensorLengths(), la = plant_.actuatorLengths();
  truth_.header() = readings_.header();
  truth_.sim_time_ns(readings_.sim_time_ns());
  truth_.pose().position_m({p.position.x(), p.position.y(), p.position.z()});
  truth_.pose().quaternion({p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()});
  for (int n = 0; n < 6; ++n) {
    truth_.sensor_lengths_m()[n] = ls(n);
    truth_.actuator_lengths_m()[n] = la(n);
    // So a benchmark knows the exact step an injection took effect in (hexapod-bench faults).
    truth_.sensor_fault()[n] = static_cast<std::uint32_t>(plant_.sensorFault(n));
    truth_.actuator_fault()[n] = static_cast<std::uint32_t>(plant_.actuatorFault(n));
    truth_.disturbance_wrench()[n] = plant_.disturbance()(n);
  }
  truth_.elevation_rad(plant_.elevation());
  truth_.structure_temperature_k(temp.structure);
}

}  // namespace hexapod::services
