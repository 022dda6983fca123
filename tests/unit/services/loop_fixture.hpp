#pragma once
// The services' per-cycle classes without DDS as one lockstep loop at 1 kHz (hexapod_sim's
// SimCycle -> EncoderCycle -> EstimatorCycle -> ControllerCycle -> ActuatorCycle -> SimCycle),
// as the services run them: test_cycle_allocations.cpp and test_actuator_faults.cpp.
#include "../control/example_law.hpp"
#include "actuator_cycle.hpp"
#include "controller_cycle.hpp"
#include "encoder_cycle.hpp"
#include "estimator_cycle.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "sim_cycle.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace hexapod::test {

using services::ActuatorCycle;
using services::ControllerCycle;
using services::ControllerParams;
using services::EncoderCycle;
using services::EstimatorCycle;
using services::SimCycle;

/// actuator_io's driver: the demand goes to the simulator as its drive message; the status is
/// the simulator's ActuatorStatus, as SimActuatorDriver reports it (age 0: lockstep).
struct PlantDriver final : io::ActuatorDriver {
  io::ActuatorDemand demand;
  services::SimCycle* sim = nullptr;
  void write(const io::ActuatorDemand& d) override { demand = d; }
  io::ActuatorStatus status() const override {
    io::ActuatorStatus s;
    if (!sim) return s;
    const msg::SimActuatorStatus& m = sim->status();
    s.force_n = m.force_n();
    s.motor_position_m = m.motor_position_m();
    s.saturated = m.saturated();
    s.brake_engaged = m.brake_engaged();
    s.valid = true;
    s.cycle = m.header().source_seq();
    return s;
  }
  std::string name() const override { return "plant"; }
};

/// What a Loop runs besides its defaults: the telescope (TelescopeState followed by the plant and
/// the controller's feed-forward) and the parts' thermal expansion (estimator corrects).
struct LoopOptions {
  double elevation = M_PI / 2;  ///< rad, at start
  bool cross_check = false;
  ThermalModel thermal;  ///< the plant's and the estimator's coefficients
  std::optional<control::TelescopeFollowerParams> telescope;  ///< the controller follows it
};

/// hexapod_sim -> encoder_io -> state_estimator -> controller -> actuator_io -> hexapod_sim,
/// in lockstep at 1 kHz on a synthetic clock (ns), as the services run it without DDS.
struct Loop {
  plant::PlantParams pp;
  SimCycle sim;
  msg::SimActuatorDrive drive;
  io::EncoderValidator validator;
  EncoderCycle encoder;
  EstimatorCycle estimator;
  ControllerCycle controller;
  PlantDriver driver;
  ActuatorCycle actuator;
  msg::Setpoint setpoint;
  std::uint64_t now_ns = 0;
  int k = 0;
  // The last Health of each, as the services hand it to ServiceHealth::set.
  dds::HealthStatus encoder_health, estimator_health, controller_health, actuator_health;

  static plant::PlantParams plantParams(double elevation) {
    plant::PlantParams p = plant::example::params();
    p.elevation = elevation;
    return p;
  }
  static io::EncoderLimits encoderLimits() {
    io::EncoderLimits l;
    l.min_length_m = 0.5;
    l.max_length_m = 2.0;
    l.max_rate_m_per_s = 0.05;
    return l;
  }
  static control::EstimatorParams estimatorParams() {
    control::EstimatorParams e;
    e.sensors.layout = SensorLayout::General;
    e.sensors.legs = plant::example::sensors();
    e.workspace.home = plant::example::home();
    e.max_residual = 1e-5;
    e.max_condition = 1e3;
    return e;
  }
  static control::CrossCheckParams crossCheckParams() {
    control::CrossCheckParams c;
    c.actuators = plant::example::actuators();
    c.sensors = plant::example::sensors();
    return c;
  }
  static ControllerParams controllerParams(double elevation) {
    ControllerParams c;
    c.law = test::exampleWeightedLaw();
    c.law.gravity = gravityAtElevation(elevation);
    // As deployed: the law clamps to actuator_io's limit, which refuses anything above it.
    c.law.force_limit.setConstant(io::ActuatorLimits{}.force_limit_n);
    // The loop-sample checks around the example's home (stroke +-0.3 m of its lengths).
    const Vector6d L = legLengths(plant::example::sensors(), plant::example::home());
    control::PoseEnvelope e;
    e.workspace.home = plant::example::home();
    for (auto* l : {&c.setpoint_checks.min_length, &c.state_checks.min_length})
      *l = L.minCoeff() - 0.3;
    for (auto* l : {&c.setpoint_checks.max_length, &c.state_checks.max_length})
      *l = L.maxCoeff() + 0.3;
    c.setpoint_checks.envelope = e;
    c.state_checks.envelope = e;
    // Lockstep: the streams restart after the lockstep timeout, not the real-time one.
    c.setpoint_checks.stream.resync_after = c.state_checks.stream.resync_after = 0.5;
    return c;
  }
  static io::ActuatorLimits actuatorLimits() {
    io::ActuatorLimits l;
    l.lockstep = true;  // the simulator paces the loop: sequence only, no wall-clock ages
    return l;
  }

  static plant::PlantParams plantParams(const LoopOptions& o) {
    plant::PlantParams p = plantParams(o.elevation);
    p.thermal = o.thermal;
    return p;
  }
  static control::EstimatorParams estimatorParams(const LoopOptions& o) {
    control::EstimatorParams e = estimatorParams();
    e.thermal = o.thermal;
    return e;
  }
  static ControllerParams controllerParams(const LoopOptions& o) {
    ControllerParams c = controllerParams(o.elevation);
    c.elevation = o.elevation;
    c.telescope = o.telescope;
    return c;
  }

  /// `elevation`: rad, the telescope's (pi/2: zenith), for the plant and the law's gravity;
  /// `cross_check`: the estimator's sensor cross-check on.
  explicit Loop(double elevation = M_PI / 2, bool cross_check = false)
      : Loop(LoopOptions{elevation, cross_check, {}, std::nullopt}) {}
  explicit Loop(const LoopOptions& o)
      : pp(plantParams(o)),
        sim(pp, 1e-3),
        validator(encoderLimits()),
        estimator(estimatorParams(o), nullptr,
                  o.cross_check ? std::optional(crossCheckParams()) : std::nullopt),
        controller(controllerParams(o), true),
        actuator(driver, actuatorLimits()) {
    driver.sim = &sim;
    hold(pp.initial_pose);
    sim.plant().setBrake(true);
    sim.fillOutputs(now_ns, true);
    // The services start with the planner's enable low (the TCS enables later): actuator_io
    // hears a disabled controller first.
    setpoint.enable(false);
    step();
    setpoint.enable(true);
  }

  void hold(const Pose& p) {
    const Vector6d L = legLengths(pp.sensors, p);
    setpoint.pose().position_m({p.position.x(), p.position.y(), p.position.z()});
    setpoint.pose().quaternion({p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()});
    for (int n = 0; n < 6; ++n) {
      setpoint.sensor_lengths_m()[n] = L(n);
      setpoint.sensor_velocity_mps()[n] = 0;
    }
    setpoint.enable(true);
  }

  /// One sample around the loop; `channel_fault`: a status bit on that channel (-1: none).
  void step(int channel_fault = -1) {
    ++k;
    now_ns += 1'000'000;
    // What SimEncoderDriver makes of the simulator's readings (the status word per channel).
    const msg::SimSensorReadings& r = sim.readings();
    io::EncoderSample s;
    s.sequence = r.header().source_seq();
    for (int n = 0; n < 6; ++n) {
      s.length_m[static_cast<std::size_t>(n)] = r.length_m()[n];
      s.status[static_cast<std::size_t>(n)] = n == channel_fault ? 1u : r.status_bits()[n];
    }
    s.temperatures_measured = r.temperatures_measured();
    s.bar_temperature_k = r.bar_temperature_k();
    s.structure_temperature_k = r.structure_temperature_k();
    const msg::SensorLengths& lengths = encoder.onSample(true, s, validator.check(s), now_ns);
    encoder_health = encoder.health();
    // The feedback of the step before: in the services' order it arrives after this step's
    // command, so the next sample finds it (state_estimator's check pairs it by motor_seq).
    const msg::PlatformState& state = estimator.onSample(lengths, k > 1 ? &feedback : nullptr);
    state_reason_empty = state.reason().size() == 0;
    last_state = state;
    estimator_health = estimator.health();
    const auto t = static_cast<std::int64_t>(now_ns);
    setpoint.header().publish_time_ns(now_ns);
    controller.onSetpoint(setpoint, t);
    REQUIRE(controller.onState(state, t) == control::StateUse::Apply);
    controller.onFeedback(actuator.feedback());  // the newest, as the service's listener has it
    const services::ControllerStep c = controller.cycle(t, true);
    controller_health = controller.health();
    REQUIRE(c.command);
    command_mode = c.command->mode();
    refusal = actuator.apply(*c.command, 1e-9 * static_cast<double>(now_ns));
    actuator_health = actuator.health();
    // The mode applied (brake_engaged is the drive's status: one cycle later).
    feedback = actuator.feedback();
    feedback_brake = feedback.mode() == msg::ACTUATOR_BRAKE;
    drive.header().source_seq(driver.demand.source_seq);
    drive.brake(driver.demand.brake);
    drive.force_n(driver.demand.force_n);
    sim.step(drive);
    sim.fillOutputs(now_ns, true);
  }
  /// A TelescopeState sample now, to the simulator and the controller (as their readers do).
  void telescope(const msg::TelescopeState& s) {
    sim.onTelescope(s);
    controller.onTelescope(s, static_cast<std::int64_t>(now_ns));
  }
  msg::ActuatorFeedback feedback;
  bool feedback_brake = true;
  msg::ActuatorMode command_mode = msg::ACTUATOR_BRAKE;  // the controller's, this step
  io::Refusal refusal = io::Refusal::None;
  bool state_reason_empty = false;
  msg::PlatformState last_state;
};

}  // namespace hexapod::test
