// A controller (re)started under a planner that is already enabled (hexapod-run --site
// restarts a service that exits) stays disabled: only a new enable edge from the planner
// closes its loop again. A second ControllerCycle fed the running lockstep loop's inputs
// (loop_fixture.hpp) stands for the restarted process.
#include "loop_fixture.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;
using test::Loop;

TEST_CASE("a restarted controller needs a new enable edge", "[services][controller]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.command_mode == msg::ACTUATOR_FORCE);  // the running loop is enabled

  services::ControllerCycle restarted(Loop::controllerParams(M_PI / 2), true);
  auto feed = [&] {
    loop.step();
    const auto t = static_cast<std::int64_t>(loop.now_ns);
    restarted.onSetpoint(loop.setpoint, t);
    restarted.onState(loop.last_state, t);
    const services::ControllerStep c = restarted.cycle(t, true);
    REQUIRE(c.command);
    return c.command->mode();
  };
  // The planner keeps sending enable = true: no edge, no force.
  for (int i = 0; i < 200; ++i) REQUIRE(feed() == msg::ACTUATOR_BRAKE);
  CHECK(restarted.health().state == msg::STATE_DISABLED);
  // DISABLE then ENABLE from the TCS: the edge enables it.
  loop.setpoint.enable(false);
  for (int i = 0; i < 5; ++i) CHECK(feed() == msg::ACTUATOR_BRAKE);
  loop.setpoint.enable(true);
  msg::ActuatorMode mode = msg::ACTUATOR_BRAKE;
  for (int i = 0; i < 50 && mode != msg::ACTUATOR_FORCE; ++i) mode = feed();
  CHECK(mode == msg::ACTUATOR_FORCE);
}

TEST_CASE("a controller that did not run for the stale latch time latches OwnStall",
          "[services][controller][fault]") {
  // SIGSTOP for 100 ms: what queued meanwhile arrives looking fresh on the controller's clock,
  // so only the gap between its own wakes shows the stall (real time; lockstep has no clock).
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  services::ControllerCycle rt(Loop::controllerParams(M_PI / 2), false);
  std::int64_t offset = 0;  // added to the loop's clock: the stall
  auto feed = [&] {
    loop.step();
    const auto t = static_cast<std::int64_t>(loop.now_ns) + offset;
    rt.onSetpoint(loop.setpoint, t);
    rt.onState(loop.last_state, t);
    const services::ControllerStep c = rt.cycle(t, true);
    REQUIRE(c.command);
    return c.command->mode();
  };
  loop.setpoint.enable(false);
  for (int i = 0; i < 5; ++i) feed();
  loop.setpoint.enable(true);
  msg::ActuatorMode mode = msg::ACTUATOR_BRAKE;
  for (int i = 0; i < 50 && mode != msg::ACTUATOR_FORCE; ++i) mode = feed();
  REQUIRE(mode == msg::ACTUATOR_FORCE);
  // A 20 ms gap (a host stall the loop rides through) is no fault.
  offset += 20'000'000;
  CHECK(feed() == msg::ACTUATOR_FORCE);
  CHECK(rt.law().fault() == control::FaultCode::None);
  // 100 ms: latched, braked, and it stays so while fresh samples come.
  offset += 100'000'000;
  CHECK(feed() == msg::ACTUATOR_BRAKE);
  CHECK(rt.law().fault() == control::FaultCode::OwnStall);
  for (int i = 0; i < 20; ++i) CHECK(feed() == msg::ACTUATOR_BRAKE);
  CHECK(rt.health().state == msg::STATE_FAULT);
  // Recovery as after any latch: the TCS's clear + enable (an enable edge).
  loop.setpoint.enable(false);
  for (int i = 0; i < 5; ++i) feed();
  loop.setpoint.enable(true);
  mode = msg::ACTUATOR_BRAKE;
  for (int i = 0; i < 50 && mode != msg::ACTUATOR_FORCE; ++i) mode = feed();
  CHECK(mode == msg::ACTUATOR_FORCE);
}

TEST_CASE("in lockstep a state waits for the setpoint of its own sample",
          "[services][controller]") {
  // The planner is outside the lockstep loop: its setpoint of sample k may come after the
  // state of k, or several samples late on a busy machine. The service runs the law only once
  // the setpoint names the state's sample (bounded by a wall-clock wait in the service).
  Loop loop;
  for (int i = 0; i < 50; ++i) loop.step();
  services::ControllerCycle lockstep(Loop::controllerParams(M_PI / 2), true);
  services::ControllerCycle rt(Loop::controllerParams(M_PI / 2), false);
  loop.step();
  const auto t = static_cast<std::int64_t>(loop.now_ns);
  const std::uint64_t k = loop.last_state.header().source_seq();
  REQUIRE(k > 3);
  msg::Setpoint sp = loop.setpoint;
  sp.header().source_seq(0);  // no sample named (as real-time setpoints): nothing to wait for
  for (auto* c : {&lockstep, &rt}) {
    c->onSetpoint(sp, t);
    c->onState(loop.last_state, t);
  }
  CHECK_FALSE(lockstep.setpointBehind());
  sp.header().source_seq(k - 3);
  sp.header().publish_time_ns(sp.header().publish_time_ns() + 1);
  for (auto* c : {&lockstep, &rt}) c->onSetpoint(sp, t);
  CHECK(lockstep.setpointBehind());
  CHECK_FALSE(rt.setpointBehind());  // real time: never waits
  sp.header().source_seq(k);
  lockstep.onSetpoint(sp, t);
  CHECK_FALSE(lockstep.setpointBehind());
}
