// The services' per-cycle code allocates nothing (issue 11 point 4): encoder_io's EncoderCycle,
// state_estimator's EstimatorCycle, the controller's ControllerCycle and actuator_io's
// ActuatorCycle, run here as one lockstep loop around hexapod_sim's SimCycle (the services'
// chain without DDS), and each fault path of theirs. The counter is the one of
// tests/unit/control/test_rt_allocations.cpp (support/allocation_counter.cpp). Every count
// follows a warm-up (start-up solve, enable, the first fault). The generated messages'
// bounded strings (PlatformState.reason) are fixed_string arrays in fastddsgen 2.3 output:
// filling a message allocates nothing.
#include "../control/example_law.hpp"
#include "../support/allocation_counter.hpp"
#include "actuator_cycle.hpp"
#include "controller_cycle.hpp"
#include "encoder_cycle.hpp"
#include "estimator_cycle.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "sim_cycle.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

using namespace hexapod;
using services::ActuatorCycle;
using services::ControllerCycle;
using services::ControllerParams;
using services::EncoderCycle;
using services::EstimatorCycle;
using services::SimCycle;

namespace {

/// actuator_io's driver: the demand goes to the simulator as its drive message.
struct PlantDriver final : io::ActuatorDriver {
  io::ActuatorDemand demand;
  /// What SimActuatorDriver reads back (null: no status, as before the cross-check: the
  /// estimator's check stays off).
  const msg::SimActuatorStatus* sim = nullptr;
  void write(const io::ActuatorDemand& d) override { demand = d; }
  io::ActuatorStatus status() const override {
    io::ActuatorStatus s;
    if (!sim) return s;
    s.force_n = sim->force_n();
    s.motor_position_m = sim->motor_position_m();
    s.saturated = sim->saturated();
    s.brake_engaged = sim->brake_engaged();
    s.sequence = sim->header().source_seq();
    s.valid = true;
    return s;
  }
  std::string name() const override { return "plant"; }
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

  static plant::PlantParams plantParams() {
    plant::PlantParams p;
    p.actuators = plant::example::actuators();
    p.sensors = plant::example::sensors();
    p.payload = plant::example::payload();
    p.initial_pose = plant::example::home();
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
  static ControllerParams controllerParams() {
    ControllerParams c;
    c.law = test::exampleWeightedLaw();
    return c;
  }

  Loop()
      : pp(plantParams()),
        sim(pp, 1e-3),
        validator(encoderLimits()),
        estimator(estimatorParams(), crossCheckParams()),
        controller(controllerParams(), true),
        actuator(driver, io::ActuatorLimits{}) {
    hold(pp.initial_pose);
    sim.plant().setBrake(true);
    sim.fillOutputs(now_ns, true);
  }

  void hold(const Pose& p) {
    const Vector6d L = legLengths(pp.sensors, p);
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
    const msg::SensorLengths& lengths = encoder.onSample(true, s, validator.check(s), now_ns);
    encoder_health = encoder.health();
    // The feedback of the step before: in the services' order it arrives after this step's
    // command, so the next sample finds it (state_estimator's check pairs it by motor_seq).
    const msg::PlatformState& state = estimator.onSample(lengths, k > 1 ? &feedback : nullptr);
    state_reason_empty = state.reason().size() == 0;
    estimator_health = estimator.health();
    controller.onState(state);
    setpoint.header().publish_time_ns(now_ns);
    const services::ControllerStep c = controller.cycle(now_ns, true, &setpoint);
    controller_health = controller.health();
    REQUIRE(c.command);
    actuator.apply(*c.command, 1e-9 * static_cast<double>(now_ns));
    actuator_health = actuator.health();
    feedback = actuator.feedback();
    feedback_brake = feedback.brake_engaged();
    drive.header().source_seq(driver.demand.source_seq);
    drive.brake(driver.demand.brake);
    drive.force_n(driver.demand.force_n);
    sim.step(drive);
    sim.fillOutputs(now_ns, true);
  }
  msg::ActuatorFeedback feedback;
  bool feedback_brake = true;
  bool state_reason_empty = false;
};

}  // namespace

TEST_CASE("services' per-cycle code: the closed loop allocates nothing and holds a step",
          "[services][alloc]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();  // warm-up: start-up solve, enable, settle
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  // A 20 um step in x and 10 urad about y, held for two seconds.
  const Pose goal =
      retract(loop.pp.initial_pose, (Vector6d() << 2e-5, 0, 0, 0, 1e-5, 0).finished());
  loop.hold(goal);
  const long made = test::allocationsDuring([&] {
    for (int i = 0; i < 2000; ++i) loop.step();
  });
  CHECK(made == 0);
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  CHECK(loop.estimator.estimate().valid);
  CHECK(loop.estimator.estimate().source == control::EstimateSource::Tracked);
  const Vector6d e = difference(loop.sim.plant().truePose(), goal);
  CHECK(e.head<3>().norm() < 1e-6);
  CHECK(e.tail<3>().norm() < 1e-6);
  CHECK_FALSE(loop.feedback_brake);
  CHECK(loop.encoder_health.reason == msg::REASON_NONE);
  CHECK(loop.estimator_health.state == msg::STATE_ENABLED);
  CHECK(loop.controller_health.state == msg::STATE_ENABLED);
  CHECK(loop.actuator_health.state == msg::STATE_ENABLED);
}

TEST_CASE(
    "services' per-cycle code: a bad channel, the refused pose and the fault allocate "
    "nothing; their texts change only with their reason",
    "[services][alloc][fault]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  // The fault path once before counting (and its recovery, checked here).
  loop.step(2);
  REQUIRE(loop.controller.law().state() == control::ControllerState::Fault);
  loop.setpoint.enable(false);
  loop.step();
  loop.setpoint.enable(true);
  for (int i = 0; i < 50; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);

  int faulted = 0, braked = 0;
  std::string encoder_text, estimator_text, controller_text;
  const long made = test::allocationsDuring([&] {
    for (int round = 0; round < 5; ++round) {
      // A device error on channel 3 for 100 samples: every stage refuses, the law latches.
      for (int i = 0; i < 100; ++i) {
        loop.step(2);
        if (loop.controller.law().state() == control::ControllerState::Fault) ++faulted;
        if (loop.feedback_brake) ++braked;
      }
      // Cleared by a falling and a rising edge of enable (the planner's sequence).
      loop.setpoint.enable(false);
      loop.step();
      loop.setpoint.enable(true);
      for (int i = 0; i < 100; ++i) loop.step();
    }
  });
  CHECK(made == 0);
  CHECK(faulted == 500);
  CHECK(braked == 500);
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  loop.step(2);
  CHECK(loop.encoder_health.reason == msg::REASON_SENSOR_CHANNEL);
  CHECK(std::string(loop.encoder_health.text) == "channel 3 device error");
  CHECK(loop.estimator_health.reason == msg::REASON_POSE_INVALID);
  CHECK(std::string(loop.estimator_health.text) == "sensor channel 3 status 3");
  CHECK(loop.controller_health.state == msg::STATE_FAULT);
  CHECK(loop.controller_health.reason == msg::REASON_CONTROL_FAULT);
  CHECK_FALSE(loop.controller_health.text.empty());
  CHECK(loop.actuator_health.reason == msg::REASON_BRAKED);
}

TEST_CASE("services' per-cycle code: stale inputs and the actuator watchdog allocate nothing",
          "[services][alloc][fault]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  int held = 0, watchdog = 0;
  const long made = test::allocationsDuring([&] {
    // The timer's wakes while no state arrives: brake at once (hold), latch after 250 ms.
    for (int i = 1; i <= 400; ++i) {
      const auto step = loop.controller.cycle(loop.now_ns + 1'000'000ull * i, false, nullptr);
      if (step.command && step.command->mode() == msg::ACTUATOR_BRAKE) ++held;
      if (loop.actuator.watchdog(1e-9 * static_cast<double>(loop.now_ns) + 1e-3 * i)) ++watchdog;
    }
  });
  CHECK(made == 0);
  // Every wake from the 4 ms timeout to the latch at 250 ms commands BRAKE; once latched (not
  // enabled) nothing is due in lockstep. The watchdog brakes on every wake after 20 ms.
  CHECK(held > 240);
  CHECK(held < 252);
  CHECK(watchdog > 370);
  CHECK(loop.controller.law().state() == control::ControllerState::Fault);
  CHECK(loop.controller.law().fault() == control::FaultCode::StaleSensors);
  CHECK(loop.actuator.health().reason == msg::REASON_INPUT_MISSING);
  CHECK(loop.actuator.feedback().brake_engaged());
}

TEST_CASE("services' per-cycle code: the estimator's message carries its reason",
          "[services][estimator]") {
  Loop loop;
  loop.step();
  CHECK(loop.estimator.estimate().valid);
  const msg::PlatformState* out = nullptr;
  msg::SensorLengths in;
  in.header().source_seq(7);
  in.length_m({1, 1, 1, 1, 1, 1});
  in.status()[4] = msg::CHANNEL_OUT_OF_RANGE;
  out = &loop.estimator.onSample(in);
  CHECK_FALSE(out->valid());
  CHECK(out->header().source_seq() == 7);
  CHECK(out->reason() == "sensor channel 5 status 1");
  CHECK(loop.estimator.reasonChanged());
  out = &loop.estimator.onSample(in);
  CHECK(out->reason() == "sensor channel 5 status 1");
  CHECK_FALSE(loop.estimator.reasonChanged());  // the same reason: no new log line
  loop.step();  // real lengths, all channels OK: valid, the reason cleared
  CHECK(loop.estimator.estimate().valid);
  CHECK(loop.state_reason_empty);
}

TEST_CASE(
    "services' per-cycle code: a 5 um jump on sensor 3 is refused by the cross-check within 5 "
    "samples, held, and after the clear the loop enables and moves",
    "[services][estimator][cross-check]") {
  Loop loop;
  loop.driver.sim = &loop.sim.status();       // the driver reports the motor positions: check on
  for (int i = 0; i < 400; ++i) loop.step();  // enable, settle, the check learns its baseline
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  REQUIRE(loop.estimator.crossCheck()->state == control::CrossCheckState::Armed);
  CHECK(std::string(loop.estimator_health.text) == "cross-check armed");
  loop.sim.plant().injectSensorFault(2, plant::SensorFault::Jump, 5e-6);
  int steps = 0;
  const long made = test::allocationsDuring([&] {
    while (loop.controller.law().state() != control::ControllerState::Fault && steps < 50) {
      loop.step();
      ++steps;
    }
  });
  CHECK(made == 0);
  CHECK(steps <= 5);
  CHECK(loop.estimator_health.state == msg::STATE_DISABLED);
  CHECK(loop.estimator_health.reason == msg::REASON_SENSOR_CHANNEL);
  CHECK(std::string(loop.estimator_health.text).rfind("sensor 3: cross-check ", 0) == 0);
  // Held: braked, and the channel stays refused while it disagrees (1 s).
  int refused = 0;
  for (int i = 0; i < 1000; ++i) {
    loop.step();
    if (loop.estimator_health.reason == msg::REASON_SENSOR_CHANNEL) ++refused;
  }
  CHECK(refused == 1000);
  CHECK(loop.feedback_brake);
  // Cleared: the channel agrees again under the brake, the estimate is valid, enable works.
  loop.sim.plant().clearFaults(2);
  int agreed_after = -1;
  for (int i = 0; i < 1000 && agreed_after < 0; ++i) {
    loop.step();
    if (!loop.estimator.crossCheck()->tripped) agreed_after = i + 1;
  }
  std::printf(
      "cross-check: sensor 3 refused after %d samples; agrees again %d samples after the clear "
      "(braked)\n",
      steps, agreed_after);
  CHECK(loop.estimator_health.state == msg::STATE_ENABLED);
  CHECK_FALSE(loop.estimator.crossCheck()->tripped);
  loop.setpoint.enable(false);
  loop.step();
  loop.setpoint.enable(true);
  for (int i = 0; i < 100; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  // A move as the planner makes it (a ramp, not a step: docs/faults.md), 20 um in x, 10 urad.
  const Vector6d delta = (Vector6d() << 2e-5, 0, 0, 0, 1e-5, 0).finished();
  const Pose goal = retract(loop.pp.initial_pose, delta);
  for (int i = 1; i <= 200; ++i) {
    loop.hold(retract(loop.pp.initial_pose, delta * (0.5 - 0.5 * std::cos(M_PI * i / 200.0))));
    loop.step();
  }
  for (int i = 0; i < 1000; ++i) loop.step();
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  CHECK(difference(loop.sim.plant().truePose(), goal).head<3>().norm() < 1e-6);
  CHECK_FALSE(loop.estimator.crossCheck()->tripped);
}
