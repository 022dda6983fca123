// The services' per-cycle code allocates nothing (issue 11 point 4): encoder_io's EncoderCycle,
// state_estimator's EstimatorCycle, the controller's ControllerCycle and actuator_io's
// ActuatorCycle, run here as one lockstep loop around hexapod_sim's SimCycle (the services'
// chain without DDS), and each fault path of theirs. The counter is the one of
// tests/unit/control/test_rt_allocations.cpp (support/allocation_counter.cpp). Every count
// follows a warm-up (start-up solve, enable, the first fault). The generated messages'
// bounded strings (PlatformState.reason) are fixed_string arrays in fastddsgen 2.3 output:
// filling a message allocates nothing.
#include "../support/allocation_counter.hpp"
#include "loop_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace hexapod;

using test::Loop;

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
  // enabled) nothing is due in lockstep. The watchdog brakes on every wake after 5 ms.
  CHECK(held > 240);
  CHECK(held < 252);
  CHECK(watchdog >= 395);
  CHECK(loop.controller.law().state() == control::ControllerState::Fault);
  CHECK(loop.controller.law().fault() == control::FaultCode::StaleSensors);
  CHECK(loop.actuator.health().reason == msg::REASON_INPUT_MISSING);
  CHECK(loop.actuator.feedback().mode() == msg::ACTUATOR_BRAKE);
  CHECK(loop.driver.demand.brake);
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
