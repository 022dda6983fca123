// Decoupled and conventional laws: lifecycle, safe state on stale / invalid input and its
// idempotence, the wrench equivalence, the feed-forward, no allocation in update(), and a
// short closed loop against the plant (with and without one cycle of delay).
#include "../support/allocation_counter.hpp"
#include "example_law.hpp"
#include "hexapod/control/conventional.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/kinematics/wrench.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <deque>
#include <limits>

using namespace hexapod;
using namespace hexapod::control;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

Pid6Params weightedGains() { return pidFromBandwidth(100.0, 20.0, 10.0); }  // docs/control.md

DecoupledParams decoupledParams() {
  DecoupledParams p;
  p.sensors = plant::example::sensors();
  p.actuators = plant::example::actuators();
  p.payload = plant::example::payload();
  p.gravity = gravityAtElevation(M_PI / 2);
  p.pid = weightedGains();
  p.inertia_weighting = true;
  return p;
}

// A valid input at the home pose with `error` (m) added to the desired lengths.
DecoupledInput homeInput(double t, double error = 0) {
  DecoupledInput in;
  in.now = in.sensor_time = in.setpoint_time = t;
  in.pose = plant::example::home();
  in.pose_valid = true;
  in.sensors_ok = true;
  in.measured_lengths = legLengths(plant::example::sensors(), in.pose);
  in.desired_lengths = in.measured_lengths.array() + error;
  return in;
}

}  // namespace

TEST_CASE("Decoupled: Disabled brakes with the holding forces, Enabled commands force",
          "[control]") {
  DecoupledController c(decoupledParams());
  CHECK(c.state() == ControllerState::Disabled);
  const Vector6d hold =
      legForcesHoldingPayload(plant::example::actuators(), plant::example::home(),
                              plant::example::payload(), gravityAtElevation(M_PI / 2));
  ActuatorCommand cmd = c.update(homeInput(0.0));
  CHECK(cmd.mode == ActuatorMode::Brake);
  CHECK((cmd.force - hold).norm() < 1e-6);
  REQUIRE(c.enable());
  cmd = c.update(homeInput(1e-3));
  CHECK(cmd.mode == ActuatorMode::Force);
  CHECK((cmd.force - hold).norm() < 1e-6);  // zero error: the feed-forward alone
  CHECK(c.virtualForces().norm() < 1e-9);
  c.disable();
  CHECK(c.state() == ControllerState::Disabled);
  CHECK(c.command().mode == ActuatorMode::Brake);
}

TEST_CASE("Decoupled: actuator forces are wrench-equivalent to the virtual forces", "[control]") {
  for (bool weighted : {false, true}) {
    DecoupledParams p = decoupledParams();
    p.inertia_weighting = weighted;
    p.inertia_feed_forward = false;
    if (!weighted) {
      p.pid.kp.setConstant(1e6);
      p.pid.output_limit.setConstant(1e4);
    }
    p.gravity_feed_forward = false;
    DecoupledController c(p);
    REQUIRE(c.enable());
    DecoupledInput in = homeInput(0.0);
    in.pose = retract(in.pose, (Vector6d() << 0.01, -0.02, 0.005, 0.003, 0.001, -0.002).finished());
    in.measured_lengths = legLengths(p.sensors, in.pose);
    in.desired_lengths = in.measured_lengths;
    in.desired_lengths(0) += 1e-5;
    in.desired_lengths(4) -= 2e-5;
    const ActuatorCommand cmd = c.update(in);
    REQUIRE(cmd.mode == ActuatorMode::Force);
    REQUIRE(c.virtualForces().norm() > 0);
    const Vector6d wa = wrenchFromLegForces(p.actuators, in.pose, cmd.force);
    const Vector6d ws = wrenchFromLegForces(p.sensors, in.pose, c.virtualForces());
    CHECK((wa - ws).norm() < 1e-9 * ws.norm());
    if (!weighted) {
      // The paper's law: virtual force = kp * error per channel (no integral yet: ki e dt).
      CHECK(c.virtualForces()(0) == Approx(1e6 * 1e-5).epsilon(1e-3));
      CHECK(c.virtualForces()(1) == Approx(0).margin(1e-9));
    }
  }
}

TEST_CASE("Decoupled: safe state on stale, invalid or ill-conditioned input; idempotent",
          "[control][fault]") {
  struct Case {
    const char* name;
    FaultCode expected;
    void (*spoil)(DecoupledInput&);
  };
  const Case cases[] = {
      {"stale sensors", FaultCode::StaleSensors, [](DecoupledInput& in) { in.sensor_time -= 0.1; }},
      {"stale setpoint", FaultCode::StaleSetpoint,
       [](DecoupledInput& in) { in.setpoint_time -= 0.1; }},
      {"bad channel status", FaultCode::SensorStatus,
       [](DecoupledInput& in) { in.sensors_ok = false; }},
      {"FK invalid", FaultCode::InvalidPose, [](DecoupledInput& in) { in.pose_valid = false; }},
      {"NaN length", FaultCode::NonFiniteInput,
       [](DecoupledInput& in) { in.measured_lengths(2) = kNaN; }},
      {"NaN pose", FaultCode::NonFiniteInput,
       [](DecoupledInput& in) { in.pose.position.x() = kNaN; }},
      {"NaN time", FaultCode::NonFiniteInput, [](DecoupledInput& in) { in.now = kNaN; }},
      {"following error", FaultCode::FollowingError,
       [](DecoupledInput& in) { in.desired_lengths(5) += 0.01; }},
  };
  for (const Case& k : cases) {
    SECTION(k.name) {
      DecoupledController c(decoupledParams());
      REQUIRE(c.enable());
      for (int i = 0; i < 50; ++i) c.update(homeInput(i * 1e-3, 1e-7));  // builds integral
      REQUIRE(c.pid().state().integral.norm() > 0);
      DecoupledInput bad = homeInput(0.05, 1e-7);
      k.spoil(bad);
      const ActuatorCommand cmd = c.update(bad);
      CHECK(c.state() == ControllerState::Fault);
      CHECK(c.fault() == k.expected);
      CHECK(cmd.mode == ActuatorMode::Brake);
      CHECK(cmd.force.allFinite());
      CHECK(c.pid().state().integral.norm() == 0);  // integrators reset
      // Idempotent: again, by hand and by input, the first reason stays.
      c.enterSafeState(FaultCode::Commanded);
      c.enterSafeState(FaultCode::StaleSensors);
      c.update(homeInput(0.06));  // good input does not leave the fault
      CHECK(c.state() == ControllerState::Fault);
      CHECK(c.fault() == k.expected);
      CHECK(c.command().mode == ActuatorMode::Brake);
      CHECK_FALSE(c.enable());  // rejected until the fault is cleared
      CHECK(c.clearFault());
      CHECK(c.state() == ControllerState::Disabled);
      CHECK(c.fault() == FaultCode::None);
      CHECK_FALSE(c.clearFault());
      CHECK(c.enable());
      CHECK(c.update(homeInput(0.07)).mode == ActuatorMode::Force);
    }
  }
  SECTION("ill-conditioned wrench mapping") {
    DecoupledParams p = decoupledParams();
    // Six parallel vertical actuators cannot resist horizontal forces: singular mapping.
    for (int n = 0; n < 6; ++n) p.actuators.base[n] = p.actuators.platform[n];
    DecoupledController c(p);
    REQUIRE(c.enable());
    c.update(homeInput(0.0, 1e-6));
    CHECK(c.state() == ControllerState::Fault);
    CHECK(c.fault() == FaultCode::IllConditioned);
    CHECK(c.command().mode == ActuatorMode::Brake);
  }
  SECTION("a commanded safe state") {
    DecoupledController c(decoupledParams());
    REQUIRE(c.enable());
    c.update(homeInput(0.0));
    c.enterSafeState(FaultCode::Commanded);
    c.enterSafeState(FaultCode::Commanded);
    CHECK(c.fault() == FaultCode::Commanded);
    CHECK(c.command().mode == ActuatorMode::Brake);
  }
}

TEST_CASE("Decoupled: a repeated sample does not integrate twice; force limits clamp",
          "[control]") {
  DecoupledController c(decoupledParams());
  REQUIRE(c.enable());
  c.update(homeInput(0.0, 1e-6));
  const Vector6d integral = c.pid().state().integral;
  DecoupledInput again = homeInput(0.0, 1e-6);
  again.now = 0.002;  // same sample, later: still fresh enough
  c.update(again);
  CHECK(c.pid().state().integral == integral);

  DecoupledParams p = decoupledParams();
  p.force_limit.setConstant(9000.0);  // below the ~9.6 kN holding force
  DecoupledController lim(p);
  REQUIRE(lim.enable());
  const ActuatorCommand cmd = lim.update(homeInput(0.0));
  CHECK(cmd.force.cwiseAbs().maxCoeff() <= 9000.0);
  CHECK(lim.forceLimitedMask() == 0x3f);
}

TEST_CASE("Decoupled and conventional update() allocate nothing", "[control]") {
  DecoupledController c(decoupledParams());
  REQUIRE(c.enable());
  ConventionalParams cp;
  cp.actuators = plant::example::actuators();
  cp.payload = plant::example::payload();
  cp.pid = weightedGains();
  ConventionalController conv(cp);
  REQUIRE(conv.enable());
  ConventionalInput ci;
  ci.desired_pose = plant::example::home();
  ci.motor_lengths = legLengths(cp.actuators, ci.desired_pose);
  ci.encoders_ok = true;
  c.update(homeInput(0.0, 1e-7));
  const long made = test::allocationsDuring([&] {
    for (int i = 1; i < 100; ++i) {
      c.update(homeInput(i * 1e-3, 1e-7));
      ci.now = ci.sample_time = ci.setpoint_time = i * 1e-3;
      conv.update(ci);
    }
  });
  CHECK(made == 0);
  CHECK(c.state() == ControllerState::Enabled);
  CHECK(conv.state() == ControllerState::Enabled);
}

TEST_CASE("Conventional: safe state on stale encoders, error is the motor-side error",
          "[control][fault]") {
  ConventionalParams cp;
  cp.actuators = plant::example::actuators();
  cp.payload = plant::example::payload();
  cp.pid.kp.setConstant(1e6);
  ConventionalController c(cp);
  REQUIRE(c.enable());
  ConventionalInput in;
  in.desired_pose = plant::example::home();
  in.motor_lengths = legLengths(cp.actuators, in.desired_pose).array() - 1e-5;
  in.encoders_ok = true;
  c.update(in);
  CHECK(c.command().mode == ActuatorMode::Force);
  CHECK(c.lengthError()(0) == Approx(1e-5));
  in.now = 1.0;  // sample_time still 0
  c.update(in);
  CHECK(c.fault() == FaultCode::StaleSensors);
  CHECK(c.command().mode == ActuatorMode::Brake);
  c.enterSafeState(FaultCode::Commanded);
  CHECK(c.fault() == FaultCode::StaleSensors);
}

TEST_CASE(
    "Closed loop: the decoupled law holds a step with stiff and soft legs, with and "
    "without one cycle of delay",
    "[control][closed-loop]") {
  for (double k : {2e8, 2e7}) {
    for (int delay : {0, 1}) {
      plant::PlantParams pp = plant::example::params();
      pp.actuator.stiffness = k;
      plant::Plant sim(pp);
      DecoupledController c(decoupledParams());
      REQUIRE(c.enable());
      // A 20 um step of the setpoint in x and 10 urad about y (the estimate is the true pose:
      // the FK is tested in the kinematics library).
      const Pose goal = retract(pp.initial_pose, (Vector6d() << 2e-5, 0, 0, 0, 1e-5, 0).finished());
      std::deque<ActuatorCommand> pipe(static_cast<std::size_t>(delay), c.command());
      for (auto& q : pipe) q.force = sim.holdingForces(pp.initial_pose);
      for (int i = 0; i < 1500; ++i) {
        const plant::SensorReading r = sim.readSensors();
        DecoupledInput in = test::inputFrom(r, sim.truePose());
        in.desired_lengths = legLengths(pp.sensors, goal);
        pipe.push_back(c.update(in));
        sim.setBrake(pipe.front().mode == ActuatorMode::Brake);
        sim.step(pipe.front().force, 1e-3);
        pipe.pop_front();
      }
      INFO("k " << k << " delay " << delay);
      CHECK(c.state() == ControllerState::Enabled);
      const Vector6d e = difference(sim.truePose(), goal);
      CHECK(e.head<3>().norm() < 5e-8);
      CHECK(e.tail<3>().norm() < 5e-8);
    }
  }
}

TEST_CASE("Closed loop: a dead estimator or a dropped sensor channel brakes within the timeout",
          "[control][closed-loop][fault]") {
  for (int scenario : {0, 1}) {
    plant::PlantParams pp = plant::example::params();
    plant::Plant sim(pp);
    DecoupledParams dp = decoupledParams();
    dp.sensor_timeout = 5e-3;
    DecoupledController c(dp);
    REQUIRE(c.enable());
    const Vector6d desired = legLengths(pp.sensors, pp.initial_pose);
    DecoupledInput last;  // what the controller last received from the "estimator"
    int fault_cycle = -1;
    const int stop_cycle = 300;
    for (int i = 0; i < 600; ++i) {
      const double now = i * 1e-3;
      if (scenario == 1 && i == stop_cycle) sim.injectSensorFault(3, plant::SensorFault::Dropped);
      if (scenario == 1 || i < stop_cycle) {  // scenario 0: the estimator dies at stop_cycle
        const plant::SensorReading r = sim.readSensors();
        last.sensor_time = r.time;
        last.measured_lengths = r.lengths;
        last.sensors_ok = r.allOk();
        last.pose = sim.truePose();
        last.pose_valid = true;
      }
      last.now = now;
      last.setpoint_time = now;
      last.desired_lengths = desired;
      const ActuatorCommand& cmd = c.update(last);
      if (c.state() == ControllerState::Fault && fault_cycle < 0) fault_cycle = i;
      sim.setBrake(cmd.mode == ActuatorMode::Brake);
      sim.step(cmd.force, 1e-3);
    }
    INFO("scenario " << scenario);
    REQUIRE(fault_cycle >= stop_cycle);
    // Stale: the first cycle whose sample is older than 5 ms. Dropped: at once.
    CHECK(fault_cycle - stop_cycle <= (scenario == 0 ? 6 : 0));
    CHECK(c.fault() == (scenario == 0 ? FaultCode::StaleSensors : FaultCode::SensorStatus));
    CHECK(sim.brake());
    // Braked: the payload stays within the springs' play of where it was.
    CHECK(difference(sim.truePose(), pp.initial_pose).head<3>().norm() < 1e-4);
  }
}
