#include "hexapod_sim.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod_sim.pb.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

namespace hexapod::services {

const char* faultName(msg::SimFaultKind k) noexcept {
  switch (k) {
    case msg::FAULT_NONE:
      return "clear";
    case msg::FAULT_SENSOR_STUCK:
      return "sensor stuck";
    case msg::FAULT_SENSOR_DROP:
      return "sensor drop";
    case msg::FAULT_SENSOR_JUMP:
      return "sensor jump";
    case msg::FAULT_SENSOR_NOISE:
      return "sensor noise";
    case msg::FAULT_SENSOR_DRIFT:
      return "sensor drift";
    case msg::FAULT_ACTUATOR_DEAD:
      return "actuator dead";
    case msg::FAULT_ACTUATOR_SATURATED:
      return "actuator saturated";
    case msg::FAULT_ACTUATOR_PARTIAL:
      return "actuator partial";
  }
  return "unknown";
}

HexapodSimParams loadHexapodSimConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::HexapodSimConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("hexapod_sim", args, m.common(), w);
  w.check(!m.geometry_file().empty(), "geometry_file", "missing");
  const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  HexapodSimParams p;
  auto& pp = p.plant;
  pp.actuators = g.actuators;
  pp.sensors = g.sensors.legs;
  pp.payload = g.payload;
  pp.initial_pose = g.home;
  w.check(m.elevation_rad() >= 0 && m.elevation_rad() <= M_PI / 2 + 1e-9, "elevation_rad",
          "must be within 0..pi/2");
  pp.elevation = m.elevation_rad();
  const auto& a = m.actuator();
  const double k = a.stiffness_n_per_m() > 0 ? a.stiffness_n_per_m() : g.actuator_axial_stiffness;
  w.check(k > 0, "actuator.stiffness_n_per_m", "missing here and in the geometry file");
  w.check(a.stiffness_scale() >= 0, "actuator.stiffness_scale", "must be > 0");
  pp.actuator.stiffness = k * (a.stiffness_scale() > 0 ? a.stiffness_scale() : 1.0);
  if (a.damping_n_s_per_m() > 0) pp.actuator.damping = a.damping_n_s_per_m();
  if (a.reflected_mass_kg() > 0) pp.actuator.reflected_mass = a.reflected_mass_kg();
  if (a.viscous_friction_n_s_per_m() > 0)
    pp.actuator.viscous_friction = a.viscous_friction_n_s_per_m();
  if (a.coulomb_friction_n() > 0) pp.actuator.coulomb_friction = a.coulomb_friction_n();
  if (a.force_limit_n() > 0) pp.actuator.force_limit = a.force_limit_n();
  if (a.servo_time_constant_s() > 0) pp.actuator.servo_time_constant = a.servo_time_constant_s();
  const auto& s = m.sensors();
  w.check(s.resolution_m() >= 0 && s.noise_sigma_m() >= 0 && s.systematic_half_range_m() >= 0,
          "sensors", "values must be >= 0");
  if (s.resolution_m() > 0) pp.sensor.resolution = s.resolution_m();
  pp.sensor.noise_sigma = s.noise_sigma_m();
  pp.sensor.systematic_half_range = s.systematic_half_range_m();
  if (s.seed() != 0) pp.sensor.seed = s.seed();
  p.rate_hz = m.rate_hz() == 0 ? 1000 : m.rate_hz();
  w.check(p.rate_hz >= 10 && p.rate_hz <= 20000, "rate_hz", "must be within 10..20000 Hz");
  p.lockstep_resend_ms = m.lockstep_resend_ms() == 0 ? 50 : m.lockstep_resend_ms();
  w.check(p.lockstep_resend_ms >= 1, "lockstep_resend_ms", "must be >= 1 ms");
  p.drive_timeout_ms = m.drive_timeout_ms() == 0 ? 5 : m.drive_timeout_ms();
  // Every watchdog in the loop at most 5 ms (issue 13).
  w.check(p.drive_timeout_ms >= 1 && p.drive_timeout_ms <= 5, "drive_timeout_ms",
          "must be within 1..5 ms");
  try {
    plant::validate(pp);
  } catch (const std::invalid_argument& e) {
    w.fail("actuator", e.what());
  }
  return p;
}

HexapodSim::HexapodSim(dds::Node& node, const dds::ServiceContext& ctx,
                       const HexapodSimParams& params)
    : params_(params),
      clock_(ctx.clock),
      cycle_(params.plant, 1.0 / params.rate_hz),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      drive_in_(node.reader<msg::SimActuatorDrive>(
          dds::topic::kSimActuatorDrive, dds::qos::kLoop,
          [this](const msg::SimActuatorDrive& d, const dds::fdds::SampleInfo&) {
            // Lockstep: only the answer to the current step may
            // wake the loop (an older drive, e.g. an actuator_io
            // watchdog brake, must not overwrite it).
            if (clock_ != dds::ClockMode::Lockstep ||
                d.header().source_seq() == expected_step_.load())
              drive_box_.put(d);
          })),
      fault_in_(
          node.reader<msg::SimFault>(dds::topic::kSimFault, dds::qos::kCommand,
                                     [this](const msg::SimFault& f, const dds::fdds::SampleInfo&) {
                                       std::lock_guard<std::mutex> l(fault_mutex_);
                                       faults_.push_back(f);
                                     })),
      readings_out_(
          node.writer<msg::SimSensorReadings>(dds::topic::kSimSensorReadings, dds::qos::kLoop)),
      status_out_(
          node.writer<msg::SimActuatorStatus>(dds::topic::kSimActuatorStatus, dds::qos::kLoop)),
      truth_out_(node.writer<msg::SimTruth>(dds::topic::kSimTruth, dds::qos::kLoop)) {
  cycle_.plant().setBrake(true);
  spdlog::info(
      "hexapod_sim: {} clock, {} Hz, payload {} kg, elevation {:.3f} rad, actuator stiffness "
      "{:.3g} N/m",
      dds::toString(clock_), params.rate_hz, params.plant.payload.mass, params.plant.elevation,
      params.plant.actuator.stiffness);
  health_.set(msg::STATE_ENABLED, msg::REASON_NONE, 0, dds::toString(clock_));
}

void HexapodSim::stop() {
  stop_.request();
  drive_box_.interrupt();
}

void HexapodSim::applyFaults() {
  std::vector<msg::SimFault> todo;
  {
    std::lock_guard<std::mutex> l(fault_mutex_);
    todo.swap(faults_);
  }
  plant::Plant& plant = cycle_.plant();
  for (const auto& f : todo) {
    try {
      applyFault(plant, f);
    } catch (const std::exception& e) {  // a bad channel or value: refused, the plant unchanged
      spdlog::error("fault injection {} refused: {}", f.command_id(), e.what());
    }
  }
}

void HexapodSim::applyFault(plant::Plant& plant, const msg::SimFault& f) {
  const int ch = static_cast<int>(f.channel());
  const double v = f.value();
  // Channels as the operator numbers them (1..6; 6 on the topic is every channel).
  spdlog::warn("fault injection {}: {} {} value {}", f.command_id(), faultName(f.kind()),
               f.channel() == 6 ? std::string("every channel") : fmt::format("channel {}", ch + 1),
               v);
  using plant::ActuatorFault;
  using plant::SensorFault;
  switch (f.kind()) {
    case msg::FAULT_NONE:
      if (f.channel() == 6)
        plant.clearFaults();
      else
        plant.clearFaults(ch);
      return;
    case msg::FAULT_SENSOR_STUCK:
      return plant.injectSensorFault(ch, SensorFault::Stuck);
    case msg::FAULT_SENSOR_DROP:
      return plant.injectSensorFault(ch, SensorFault::Dropped);
    case msg::FAULT_SENSOR_JUMP:
      return plant.injectSensorFault(ch, SensorFault::Jump, v);
    case msg::FAULT_SENSOR_NOISE:
      return plant.injectSensorFault(ch, SensorFault::Noise, v);
    case msg::FAULT_SENSOR_DRIFT:
      return plant.injectSensorFault(ch, SensorFault::Drift, v);
    case msg::FAULT_ACTUATOR_DEAD:
      return plant.injectActuatorFault(ch, ActuatorFault::Dead);
    case msg::FAULT_ACTUATOR_SATURATED:
      return plant.injectActuatorFault(ch, ActuatorFault::Saturated, v);
    case msg::FAULT_ACTUATOR_PARTIAL:
      return plant.injectActuatorFault(ch, ActuatorFault::Partial, v);
  }
  throw std::invalid_argument("unknown fault kind " + std::to_string(static_cast<int>(f.kind())));
}

void HexapodSim::publishOutputs() {
  cycle_.fillOutputs(dds::wallNs(), clock_ == dds::ClockMode::Lockstep);
  readings_out_->write(cycle_.readings());
  status_out_->write(cycle_.status());
  truth_out_->write(cycle_.truth());
}

void HexapodSim::stepWith(const msg::SimActuatorDrive& d) {
  applyFaults();
  cycle_.step(d);
  expected_step_ = cycle_.steps();
  health_.cycle();
}

void HexapodSim::runRealTime() {
  dds::PeriodicClock clock(std::chrono::nanoseconds(static_cast<long long>(1e9 / params_.rate_hz)));
  msg::SimActuatorDrive drive;
  drive.brake(true);
  std::chrono::steady_clock::duration age{};
  const auto timeout =
      std::chrono::microseconds(static_cast<long long>(params_.drive_timeout_ms * 1e3));
  publishOutputs();
  while (!stop_.requested()) {
    const bool in_time = clock.wait();
    if (!drive_box_.latest(drive, &age) || age > timeout)
      drive.brake(true);  // amplifiers' own watchdog
    stepWith(drive);
    if (!in_time) health_.cycle(true);
    publishOutputs();
  }
}

void HexapodSim::runLockstep() {
  std::uint64_t seen = 0;
  msg::SimActuatorDrive drive;
  const auto resend =
      std::chrono::microseconds(static_cast<long long>(params_.lockstep_resend_ms * 1e3));
  publishOutputs();
  auto deadline = std::chrono::steady_clock::now() + resend;
  while (!stop_.requested()) {
    if (drive_box_.waitNewer(seen, drive, deadline)) {
      if (drive.header().source_seq() != cycle_.steps()) continue;  // an answer to an older step
      stepWith(drive);
      publishOutputs();
      deadline = std::chrono::steady_clock::now() + resend;
    } else if (!stop_.requested()) {
      publishOutputs();  // nobody answered (start-up, lost sample): send the same step again
      deadline = std::chrono::steady_clock::now() + resend;
    }
  }
}

void HexapodSim::run() {
  if (clock_ == dds::ClockMode::Lockstep)
    runLockstep();
  else
    runRealTime();
  spdlog::info("hexapod_sim: stopped after {} steps ({:.3f} s simulated)", cycle_.steps(),
               cycle_.plant().time());
}

}  // namespace hexapod::services
