// actuator_io's ActuatorCycle in the lockstep loop with the plant (loop_fixture.hpp): a dead,
// saturated or partial drive injected while moving is caught within 5 cycles and named, the
// brakes hold, the controller follows into its safe state; clear + enable + a move work
// afterwards. Garbage commands from a second writer are refused and counted, none reaches the
// driver; a command older than one hardware cycle is dropped.
#include "hexapod/plant/brake_bound.hpp"
#include "loop_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using namespace hexapod;
using test::Loop;

namespace {

Vector6d excursion(const Pose& a, const Pose& b) { return difference(a, b); }

struct Run {
  int detect_steps = -1, controller_steps = -1;
  double excursion_m = 0, excursion_rad = 0;
  double bound_m = 0, bound_rad = 0;  // the model's bound (docs/faults.md)
};

/// The model's bound (plant::brakeBound, docs/actuator_faults.md) for the fault's force change
/// on leg n, acting for the faulty cycles.
void bound(Run& r, const plant::Plant& plant, const Pose& at_fault, double dF, int n,
           const Vector6d& twist, int faulty_cycles) {
  const plant::BrakeBound b = plant::brakeBound(plant.params().actuator, plant.params().actuators,
                                                at_fault, n, dF, twist, 1e-3 * faulty_cycles);
  r.bound_m = b.translation_m;
  r.bound_rad = b.rotation_rad;
}

/// Enabled and moving (a 50 um ramp in x, 20 urad about y), the fault at step 0.
Run injectWhileMoving(Loop& loop, plant::ActuatorFault kind, double value) {
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  const Pose start = loop.sim.plant().truePose();
  for (int i = 1; i <= 200; ++i) {
    const double s = 1e-3 * i;  // 0.2 s ramp: 250 um/s, 100 urad/s
    loop.hold(
        retract(start, (Vector6d() << 5e-5 * s / 0.2, 0, 0, 0, 2e-5 * s / 0.2, 0).finished()));
    loop.step();
  }
  REQUIRE_FALSE(loop.driver.demand.brake);
  const Pose at_fault = loop.sim.plant().truePose();
  const Vector6d twist = loop.sim.plant().trueTwist();
  const double f = loop.sim.plant().driveForces()(1);
  const double dF =
      plant::faultForceChange(kind, value, f, loop.sim.plant().params().actuator.force_limit);
  loop.sim.plant().injectActuatorFault(1, kind, value);  // hexapod_sim: before the step
  Run r;
  for (int k = 1; k <= 1000; ++k) {
    loop.step();
    if (r.detect_steps < 0 && loop.driver.demand.brake) r.detect_steps = k;
    if (r.controller_steps < 0 && loop.command_mode == msg::ACTUATOR_BRAKE) r.controller_steps = k;
    const Vector6d e = excursion(loop.sim.plant().truePose(), at_fault);
    r.excursion_m = std::max(r.excursion_m, e.head<3>().norm());
    r.excursion_rad = std::max(r.excursion_rad, e.tail<3>().norm());
    if (r.detect_steps > 0) REQUIRE(loop.driver.demand.brake);  // held for 1 s
  }
  // detect_steps counts drives written since the injection; the faulty drive acted in the
  // steps before the braking one.
  bound(r, loop.sim.plant(), at_fault, dF, 1, twist, r.detect_steps - 1);
  std::printf("  leg 2 force %.0f N, change %.0f N\n", f, dF);
  return r;
}

void recover(Loop& loop) {
  loop.sim.plant().clearFaults(1);  // FAULT_NONE channel 1
  loop.setpoint.enable(false);      // the TCS's clear: the planner drops enable ...
  loop.step();
  loop.setpoint.enable(true);  // ... and raises it again
  for (int i = 0; i < 5; ++i) loop.step();
  CHECK_FALSE(loop.actuator.output().latched());
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  // A move completes: 20 um in z, settled within a second.
  const Pose goal =
      retract(loop.sim.plant().truePose(), (Vector6d() << 0, 0, 2e-5, 0, 0, 0).finished());
  loop.hold(goal);
  for (int i = 0; i < 1000; ++i) loop.step();
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  CHECK(difference(loop.sim.plant().truePose(), goal).head<3>().norm() < 1e-6);
}

}  // namespace

TEST_CASE("actuator faults in lockstep: dead, saturated, partial caught within 5 cycles",
          "[services][actuator][faults]") {
  struct Case {
    const char* name;
    plant::ActuatorFault kind;
    double value;
  };
  for (const Case c : {Case{"dead", plant::ActuatorFault::Dead, 0},
                       Case{"saturated", plant::ActuatorFault::Saturated, 5e4},
                       Case{"saturated 20 kN", plant::ActuatorFault::Saturated, 2e4},
                       Case{"partial 50 %", plant::ActuatorFault::Partial, 0.5}}) {
    DYNAMIC_SECTION(c.name) {
      Loop loop;
      const Run r = injectWhileMoving(loop, c.kind, c.value);
      std::printf(
          "actuator %-16s detect %d steps, controller BRAKE %d steps, excursion %.2f um "
          "%.2f urad, model bound %.2f um %.2f urad\n",
          c.name, r.detect_steps, r.controller_steps, 1e6 * r.excursion_m, 1e6 * r.excursion_rad,
          1e6 * r.bound_m, 1e6 * r.bound_rad);
      CHECK(r.excursion_m <= r.bound_m);
      CHECK(r.excursion_rad <= r.bound_rad);
      CHECK(r.detect_steps >= 1);
      CHECK(r.detect_steps <= 5);
      CHECK(r.controller_steps >= 1);
      CHECK(r.controller_steps <= 5);
      const io::ActuatorVerdict& f = loop.actuator.output().fault();
      CHECK(f.channel == 1);
      CHECK(loop.actuator.feedback().fault_channel() == 1);
      CHECK(loop.actuator.feedback().fault_code() != 0);
      CHECK(loop.actuator.health().state == msg::STATE_FAULT);
      CHECK(loop.actuator.health().reason == msg::REASON_ACTUATOR_FAULT);
      CHECK_THAT(std::string(loop.actuator.health().text), Catch::StartsWith("actuator 2 "));
      CHECK(loop.controller.law().fault() == control::FaultCode::ActuatorFault);
      CHECK(loop.controller.health().state == msg::STATE_FAULT);
      recover(loop);
    }
  }
}

TEST_CASE("actuator health in lockstep: no false trip at zenith and horizon, moves and brakes",
          "[services][actuator][nominal]") {
  for (const double elevation : {M_PI / 2, M_PI / 3, M_PI / 4}) {
    DYNAMIC_SECTION("elevation " << elevation) {
      Loop loop(elevation);
      for (int round = 0; round < 3; ++round) {
        for (int i = 0; i < 300; ++i) loop.step();  // enable (release the brakes), settle
        INFO("round " << round << ": controller "
                      << control::toString(loop.controller.law().fault()) << ", actuator_io "
                      << loop.actuator.health().text << ", refused "
                      << loop.actuator.output().refused() << " (last "
                      << io::toString(loop.actuator.output().lastRefusal()) << ")");
        REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
        // Steps of 200 um and 100 urad (the PID's force steps), then back.
        const Pose home = loop.sim.plant().truePose();
        loop.hold(retract(home, (Vector6d() << 2e-4, -1e-4, 1e-4, 1e-4, 0, -1e-4).finished()));
        for (int i = 0; i < 500; ++i) loop.step();
        loop.hold(home);
        for (int i = 0; i < 500; ++i) loop.step();
        loop.setpoint.enable(false);  // brake engage; the next round releases them
        for (int i = 0; i < 50; ++i) loop.step();
        loop.setpoint.enable(true);
      }
      INFO(loop.actuator.health().text);
      CHECK_FALSE(loop.actuator.output().latched());
      CHECK(loop.actuator.output().refused() == 0);
      CHECK(loop.controller.law().fault() == control::FaultCode::None);
    }
  }
}

TEST_CASE("actuator faults in lockstep: the latch stays while the drive is still bad",
          "[services][actuator][faults]") {
  Loop loop;
  injectWhileMoving(loop, plant::ActuatorFault::Dead, 0);
  loop.setpoint.enable(false);  // clear + enable without repairing the drive
  loop.step();
  loop.setpoint.enable(true);
  for (int i = 0; i < 20; ++i) loop.step();
  CHECK(loop.actuator.output().latched());
  CHECK(loop.driver.demand.brake);
  CHECK(loop.controller.law().state() == control::ControllerState::Fault);
  recover(loop);
}

TEST_CASE("actuator commands in lockstep: garbage from a second writer is refused, never applied",
          "[services][actuator][refuse]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int sent = 0;
  for (int i = 0; i < 200; ++i) {
    loop.step();
    const io::ActuatorDemand before = loop.driver.demand;
    const std::uint64_t seq = loop.sim.steps();  // the cycle the real command answers
    msg::ActuatorCommand g;
    g.mode(msg::ACTUATOR_FORCE);
    g.state(1);
    g.header().source_seq(seq);
    g.force_n({1e3, 1e3, 1e3, 1e3, 1e3, 1e3});
    switch (i % 7) {
      case 0:
        g.force_n()[i % 6] = nan;
        break;
      case 1:
        g.force_n()[i % 6] = 1e9;
        break;
      case 2:
        g.mode(static_cast<msg::ActuatorMode>(7));
        break;
      case 3:
        g.state(2);  // FORCE from a faulted controller
        break;
      case 4:
        g.header().source_seq(seq - 5);  // old
        break;
      case 5:
        g.header().source_seq(seq + 1000);  // from the future
        break;
      case 6:
        g.state(77);
        break;
    }
    const double now = 1e-9 * static_cast<double>(loop.now_ns);
    CHECK(loop.actuator.apply(g, now) != io::Refusal::None);
    ++sent;
    CHECK(loop.driver.demand.force_n == before.force_n);
    CHECK(loop.driver.demand.source_seq == before.source_seq);
  }
  CHECK(loop.actuator.output().refused() == static_cast<std::uint64_t>(sent));
  CHECK(loop.actuator.feedback().refused() == static_cast<std::uint64_t>(sent));
  CHECK(loop.controller.law().state() == control::ControllerState::Enabled);
  CHECK_FALSE(loop.actuator.output().latched());
}

TEST_CASE("actuator commands in lockstep: a FORCE command older than one cycle is dropped",
          "[services][actuator][age]") {
  Loop loop;
  for (int i = 0; i < 300; ++i) loop.step();
  REQUIRE(loop.controller.law().state() == control::ControllerState::Enabled);
  const io::ActuatorDemand before = loop.driver.demand;
  msg::ActuatorCommand old;
  old.mode(msg::ACTUATOR_FORCE);
  old.state(1);
  old.header().source_seq(loop.sim.steps() - 2);
  old.force_n(before.force_n);
  CHECK(loop.actuator.apply(old, 0) == io::Refusal::OutOfSequence);
  // After a lost cycle (the hardware ran on) the same rule as Stale: hw - s > 1.
  loop.sim.step(loop.drive);
  loop.sim.step(loop.drive);
  loop.sim.fillOutputs(loop.now_ns, true);
  old.header().source_seq(loop.sim.steps() - 2);
  CHECK(loop.actuator.apply(old, 0) == io::Refusal::Stale);
  CHECK(loop.driver.demand.source_seq == before.source_seq);
  // The default watchdog is the 5 ms.
  CHECK(io::ActuatorLimits{}.command_timeout_s == 5e-3);
}
