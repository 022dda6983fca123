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
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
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
    // The timer's wakes while no state arrives: brake at once (hold), latch after 50 ms.
    for (int i = 1; i <= 400; ++i) {
      const auto step =
          loop.controller.cycle(static_cast<std::int64_t>(loop.now_ns + 1'000'000ull * i), false);
      if (step.command && step.command->mode() == msg::ACTUATOR_BRAKE) ++held;
      if (loop.actuator.watchdog(1e-9 * static_cast<double>(loop.now_ns) + 1e-3 * i)) ++watchdog;
    }
  });
  CHECK(made == 0);
  // Every wake from the 4 ms timeout to the latch at 50 ms commands BRAKE; once latched (not
  // enabled) nothing is due in lockstep. The watchdog brakes on every wake after 5 ms.
  CHECK(held > 44);
  CHECK(held < 53);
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

TEST_CASE(
    "services' per-cycle code: garbage and out-of-order setpoints and states from a second "
    "writer are refused, counted, never applied, and allocate nothing",
    "[services][alloc][checks]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  const Pose start = loop.sim.plant().truePose();
  std::mt19937_64 rng(2026);
  auto garbage = [&](int k) {
    double d = 0;
    const std::uint64_t bits = rng();
    switch (k % 6) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return -std::numeric_limits<double>::infinity();
      case 2:
        return 1e300;
      case 3:
        std::memcpy(&d, &bits, sizeof d);  // random bytes as a double
        return d;
      case 4:
        return 1.2 + 1e-3 * static_cast<double>(bits % 1000);  // plausible lengths
      default:
        return 0.0;
    }
  };
  msg::Setpoint sp;
  msg::PlatformState st;
  int accepted = 0;
  const long made = test::allocationsDuring([&] {
    for (int k = 0; k < 1000; ++k) {
      const auto t = static_cast<std::int64_t>(loop.now_ns) + 500'000;
      // Garbage content, or a good copy with an old / far-future sequence or another writer.
      sp = loop.setpoint;
      st = loop.last_state;
      const std::uint64_t seq = loop.last_state.header().source_seq();
      const int kind = k % 4;
      if (kind == 0) {
        for (int n = 0; n < 6; ++n) {
          sp.sensor_lengths_m()[n] = garbage(k + n);
          sp.sensor_velocity_mps()[n] = garbage(k + n + 1);
          st.sensor_lengths_m()[n] = garbage(k + n + 2);
        }
        for (int i = 0; i < 3; ++i) st.pose().position_m()[i] = garbage(k + i);
        for (int i = 0; i < 4; ++i) sp.pose().quaternion()[i] = garbage(k + i + 3);
        st.header().source_seq(seq + 1);
      } else if (kind == 1) {
        st.header().source_seq(seq - 1 - rng() % 100);  // old
        sp.sensor_velocity_mps()[k % 6] = 0.2;          // beyond the rate limit
      } else if (kind == 2) {
        st.header().source_seq(seq + 100'000 + rng() % 1000);          // far ahead
        for (int n = 0; n < 6; ++n) sp.sensor_lengths_m()[n] += 2e-3;  // a 2 mm step
      } else {
        st.header().source_seq(seq);  // a duplicate with other content
        st.pose().position_m()[0] += 1e-4;
        sp.enable(false);  // from another writer: would disable the loop
      }
      const std::uint64_t writer = kind == 3 ? 42 : 0;
      if (loop.controller.onSetpoint(sp, t, writer)) ++accepted;
      if (loop.controller.onState(st, t, writer) != control::StateUse::Refused) ++accepted;
      loop.step();
    }
  });
  CHECK(made == 0);
  CHECK(accepted == 0);
  CHECK(loop.controller.refusedSetpoints() == 1000);
  CHECK(loop.controller.refusedStates() == 1000);
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  const Vector6d e = difference(loop.sim.plant().truePose(), start);
  CHECK(e.head<3>().norm() < 1e-6);
  CHECK(e.tail<3>().norm() < 1e-6);
  // Counted in Health: the text names the counts and the last refused field, rewritten at most
  // once a second (so a second on, the last count is in).
  for (int i = 0; i < 1100; ++i) loop.step();
  const std::string text(loop.controller_health.text);
  CHECK(text.find("refused 1000 setpoints, 1000 states") == 0);
}

TEST_CASE(
    "services' per-cycle code: ages run from arrival on the receiver's clock; a stamp from the "
    "future is not fresh",
    "[services][checks]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  msg::PlatformState st = loop.last_state;
  st.header().source_seq(st.header().source_seq() + 1);
  st.header().source_time_ns(std::numeric_limits<std::uint64_t>::max() / 2);  // far future
  st.header().publish_time_ns(std::numeric_limits<std::uint64_t>::max() / 2);
  msg::Setpoint sp = loop.setpoint;
  sp.header().publish_time_ns(std::numeric_limits<std::uint64_t>::max() / 2);
  const auto t0 = static_cast<std::int64_t>(loop.now_ns) + 1'000'000;
  REQUIRE(loop.controller.onSetpoint(sp, t0));
  REQUIRE(loop.controller.onState(st, t0) == control::StateUse::Apply);
  const auto run = loop.controller.cycle(t0, true);
  REQUIRE(run.command);
  CHECK(run.command->mode() == msg::ACTUATOR_FORCE);
  // Nothing arrives after it: the timer's wake past the state timeout (the test law's, the
  // lockstep figure) brakes, whatever the stamps say.
  const double timeout = loop.controllerParams(M_PI / 2).supervisor.state_timeout;
  const auto late = t0 + static_cast<std::int64_t>(1e9 * timeout) + 1'000'000;
  const auto held = loop.controller.cycle(late, false);
  REQUIRE(held.command);
  CHECK(held.command->mode() == msg::ACTUATOR_BRAKE);
  CHECK(held.command->input_stale());
}

TEST_CASE("services' per-cycle code: the estimator refuses old, rewritten and non-finite samples",
          "[services][estimator][checks]") {
  Loop loop;
  loop.step();
  msg::SensorLengths in;
  in.header().source_seq(1000);
  in.length_m({1.2, 1.2, 1.2, 1.2, 1.2, 1.2});
  CHECK(loop.estimator.accept(in, 0));
  CHECK(loop.estimator.accept(in, 100'000));  // re-sent unchanged: solved again
  msg::SensorLengths b = in;
  b.length_m()[2] = 1.25;
  CHECK_FALSE(loop.estimator.accept(b, 200'000));  // the same sequence, other lengths
  b.header().source_seq(999);
  CHECK_FALSE(loop.estimator.accept(b, 300'000));  // older
  b.header().source_seq(1001);
  b.length_m()[4] = NAN;
  CHECK_FALSE(loop.estimator.accept(b, 400'000));  // NaN on a channel with status OK
  b.status()[4] = msg::CHANNEL_NOT_FINITE;
  CHECK(loop.estimator.accept(b, 500'000));  // flagged: the estimator's status check
  b.header().source_seq(1002);
  CHECK_FALSE(loop.estimator.accept(b, 600'000, 77));  // a second writer
  CHECK(loop.estimator.refused() == 4);
  CHECK(std::string(loop.estimator.reportRefusals()) ==
        "refused 4 sensor samples; last: second writer (another one is in use)");
}
