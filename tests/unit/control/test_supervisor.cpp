// The controller service's input supervision (ages from arrival) without DDS: stale inputs hold
// (brake) at once, latch the fault only when they stay stale, a short stall resumes; the enable
// request drives the law; and the whole decision chain with a real DecoupledController when
// the estimator dies (its platform states stop).
#include "example_law.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/supervisor.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/plant/example.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod;
using namespace hexapod::control;

namespace {

SupervisorParams params() {
  SupervisorParams p;
  p.state_timeout = 4e-3;
  p.setpoint_timeout = 50e-3;
  p.stale_fault_after = 0.25;
  return p;
}

DecoupledController makeLaw() { return DecoupledController(test::exampleWeightedLaw()); }

DecoupledInput homeSample(double t) {
  DecoupledInput in;
  in.now = in.sensor_time = in.setpoint_time = t;
  in.pose = plant::example::home();
  in.pose_valid = in.sensors_ok = true;
  in.measured_lengths = legLengths(plant::example::sensors(), in.pose);
  in.desired_lengths = in.measured_lengths.array() + 1e-7;
  return in;
}

}  // namespace

TEST_CASE("supervisor: fresh inputs run; a stale state holds at once and latches later",
          "[control][fault]") {
  InputSupervisor s(params());
  CHECK(s.decide(0.0, 1e-3, 1e-3, true).action == InputAction::Run);
  auto d = s.decide(1.0, 4.1e-3, 1e-3, true);
  CHECK(d.action == InputAction::Hold);
  CHECK(d.reason == FaultCode::StaleSensors);
  CHECK(s.decide(1.2499, 0.25, 1e-3, true).action == InputAction::Hold);
  d = s.decide(1.25, 0.25, 1e-3, true);
  CHECK(d.action == InputAction::Latch);
  CHECK(d.reason == FaultCode::StaleSensors);
}

TEST_CASE("supervisor: a stall shorter than stale_fault_after resumes without a fault",
          "[control][fault]") {
  InputSupervisor s(params());
  CHECK(s.decide(0.0, 0.0, 0.0, true).action == InputAction::Run);
  for (double t = 0.005; t < 0.2; t += 0.0005)
    REQUIRE(s.decide(t, t, t, true).action == InputAction::Hold);
  CHECK(s.decide(0.2, 0.0, 0.0, true).action == InputAction::Run);
  // The stale clock restarts: a new gap needs its own 250 ms to latch.
  CHECK(s.decide(0.3, 0.01, 0.0, true).action == InputAction::Hold);
  CHECK(s.decide(0.54, 0.25, 0.0, true).action == InputAction::Hold);
  CHECK(s.decide(0.55, 0.26, 0.0, true).action == InputAction::Latch);
}

TEST_CASE("supervisor: stale setpoint, never-received and NaN ages, disabled law",
          "[control][fault]") {
  InputSupervisor s(params());
  auto d = s.decide(0.0, 0.0, 0.051, true);
  CHECK(d.action == InputAction::Hold);
  CHECK(d.reason == FaultCode::StaleSetpoint);
  InputSupervisor s2(params());
  CHECK(s2.decide(0.0, INFINITY, 0.0, true).reason == FaultCode::StaleSensors);
  CHECK(s2.decide(0.0, NAN, 0.0, true).action != InputAction::Run);
  // A disabled (already braking) law is never stale.
  InputSupervisor s3(params());
  CHECK(s3.decide(0.0, INFINITY, INFINITY, false).action == InputAction::Run);
  SupervisorParams bad = params();
  bad.stale_fault_after = 0;
  CHECK_THROWS_WITH(InputSupervisor(bad), Catch::Contains("stale_fault_after"));
}

TEST_CASE("outputMode: force only when the law commands force, is enabled and inputs run",
          "[control]") {
  const ActuatorCommand force{Vector6d::Zero(), ActuatorMode::Force};
  const ActuatorCommand brake{Vector6d::Zero(), ActuatorMode::Brake};
  CHECK(outputMode(force, ControllerState::Enabled, InputAction::Run) == ActuatorMode::Force);
  CHECK(outputMode(force, ControllerState::Enabled, InputAction::Hold) == ActuatorMode::Brake);
  CHECK(outputMode(force, ControllerState::Enabled, InputAction::Latch) == ActuatorMode::Brake);
  CHECK(outputMode(force, ControllerState::Fault, InputAction::Run) == ActuatorMode::Brake);
  CHECK(outputMode(brake, ControllerState::Enabled, InputAction::Run) == ActuatorMode::Brake);
}

TEST_CASE("followEnable: rising edge clears a latched fault and enables, falling disables",
          "[control]") {
  DecoupledController law = makeLaw();
  bool last = false;
  CHECK_FALSE(followEnable(law, false, last));
  CHECK(law.state() == ControllerState::Disabled);
  CHECK(followEnable(law, true, last));
  CHECK(law.state() == ControllerState::Enabled);
  law.enterSafeState(FaultCode::StaleSensors);
  // Level still high: no edge, the fault stays latched.
  CHECK_FALSE(followEnable(law, true, last));
  CHECK(law.state() == ControllerState::Fault);
  CHECK(followEnable(law, false, last));
  CHECK(law.state() == ControllerState::Fault);  // disable does not leave Fault
  CHECK(followEnable(law, true, last));
  CHECK(law.state() == ControllerState::Enabled);
  CHECK(law.fault() == FaultCode::None);
  CHECK(followEnable(law, false, last));
  CHECK(law.state() == ControllerState::Disabled);
}

TEST_CASE(
    "estimator dies: the service logic brakes on the first check past 4 ms, latches at 250 ms",
    "[control][fault]") {
  // What the controller service does on every wake (sample or 0.5 ms timer), without DDS.
  DecoupledController law = makeLaw();
  InputSupervisor sup(params());
  bool last = false;
  followEnable(law, true, last);
  double last_sample = 0;
  ActuatorMode mode = ActuatorMode::Brake;
  for (int k = 0; k < 100; ++k) {  // 100 ms closed loop at 1 kHz
    const double t = k * 1e-3;
    last_sample = t;
    const auto d = sup.decide(t, 0.0, 0.0, law.state() == ControllerState::Enabled);
    REQUIRE(d.action == InputAction::Run);
    law.update(homeSample(t));
    mode = outputMode(law.command(), law.state(), d.action);
  }
  REQUIRE(mode == ActuatorMode::Force);
  // No more platform states. The timer wakes every 0.5 ms.
  double first_brake = -1, latched = -1;
  for (double t = last_sample + 0.5e-3; t < last_sample + 0.4; t += 0.5e-3) {
    const auto d = sup.decide(t, t - last_sample, 0.0, law.state() == ControllerState::Enabled);
    if (d.action == InputAction::Latch) law.enterSafeState(d.reason);
    mode = outputMode(law.command(), law.state(), d.action);
    if (mode == ActuatorMode::Brake && first_brake < 0) first_brake = t - last_sample;
    if (law.state() == ControllerState::Fault && latched < 0) latched = t - last_sample;
  }
  CHECK(first_brake > 4e-3);
  CHECK(first_brake <= 4.5e-3 + 1e-9);  // the timeout plus one check period
  CHECK(latched == Approx(0.254).margin(1e-3));
  CHECK(law.fault() == FaultCode::StaleSensors);
  CHECK(law.command().mode == ActuatorMode::Brake);
}
