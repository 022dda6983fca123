#include "sim_cycle.hpp"

#include <cmath>

namespace hexapod::services {

SimCycle::SimCycle(const plant::PlantParams& params, double dt)
    : plant_(params), dt_(dt), force_limit_(params.actuator.force_limit) {}

void SimCycle::step(const msg::SimActuatorDrive& d) {
  if (d.brake() != plant_.brake()) plant_.setBrake(d.brake());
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
  }
}

}  // namespace hexapod::services
