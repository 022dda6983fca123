// The decoupled law's actuator friction feed-forward (DecoupledParams::friction_feed_forward):
// it equals the friction the plant model produces for the planned motion, is zero at rest,
// leaves the law unchanged when disabled, is validated, and a model 30 % off still beats none
// in a closed loop against the plant (the PID corrects what the model misses).
#include "example_law.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

using namespace hexapod;
using namespace hexapod::control;

namespace {

DecoupledParams lawParams(double scale) {
  DecoupledParams p = test::exampleWeightedLaw();
  const plant::ActuatorParams a;  // the plant model's drive train
  p.friction_feed_forward.enabled = scale > 0;
  p.friction_feed_forward.viscous = scale * a.viscous_friction;
  p.friction_feed_forward.coulomb = scale * a.coulomb_friction;
  p.friction_feed_forward.coulomb_velocity = a.coulomb_velocity;
  return p;
}

const Vector6d kTwist =
    (Vector6d() << 6e-3, -4e-3, 2e-3, 1e-3, -2e-3, 5e-4).finished();  // m/s, rad/s

// At `pose`, measured = desired lengths, the setpoint moving with `twist`.
DecoupledInput movingInput(double t, const Pose& pose, const Vector6d& twist) {
  DecoupledInput in;
  in.now = in.sensor_time = in.setpoint_time = t;
  in.pose = pose;
  in.pose_valid = in.sensors_ok = true;
  in.measured_lengths = in.desired_lengths = legLengths(plant::example::sensors(), pose);
  in.desired_rates = lengthJacobian(plant::example::sensors(), pose) * twist;
  return in;
}

}  // namespace

TEST_CASE("Friction feed-forward: the plant's friction for the planned actuator velocities",
          "[control][friction]") {
  const Pose pose = retract(plant::example::home(),
                            (Vector6d() << 0.02, -0.01, 0.01, 0.004, -0.003, 0.002).finished());
  DecoupledController c(lawParams(1.0));
  REQUIRE(c.enable());
  const ActuatorCommand cmd = c.update(movingInput(0.0, pose, kTwist));
  REQUIRE(cmd.mode == ActuatorMode::Force);
  // The actuator velocities independently: central difference of the actuator lengths along
  // the twist (not through either Jacobian).
  const double h = 1e-4;
  const Vector6d va = (legLengths(plant::example::actuators(), retract(pose, h * kTwist)) -
                       legLengths(plant::example::actuators(), retract(pose, -h * kTwist))) /
                      (2 * h);
  const plant::ActuatorParams a;
  // Both regimes of the smoothed Coulomb term: some actuators below, some above v_c.
  CHECK(va.cwiseAbs().minCoeff() < a.coulomb_velocity);
  CHECK(va.cwiseAbs().maxCoeff() > a.coulomb_velocity);
  for (int n = 0; n < 6; ++n) {
    INFO("actuator " << n + 1 << " v " << va(n));
    // The plant's friction on a motor moving at va(n) (plant.cpp: c v + Fc tanh(v / v_c)).
    const double plant_friction =
        a.viscous_friction * va(n) + a.coulomb_friction * std::tanh(va(n) / a.coulomb_velocity);
    CHECK(c.frictionFeedForward()(n) == Approx(plant_friction).epsilon(1e-6));
  }
  // It is in the command: the same input with the feed-forward off differs by exactly it.
  DecoupledController off(lawParams(0.0));
  REQUIRE(off.enable());
  const ActuatorCommand plain = off.update(movingInput(0.0, pose, kTwist));
  CHECK((cmd.force - plain.force - c.frictionFeedForward()).norm() < 1e-6);
}

TEST_CASE("Friction feed-forward: zero at rest, the law unchanged when disabled",
          "[control][friction]") {
  const Pose home = plant::example::home();
  DecoupledController on(lawParams(1.0)), off(lawParams(0.0)), defaults(lawParams(0.0));
  DecoupledParams d = lawParams(0.0);
  d.friction_feed_forward = FrictionFeedForward{};
  CHECK_FALSE(FrictionFeedForward{}.enabled);  // off unless configured
  DecoupledController untouched(d);
  REQUIRE(on.enable());
  REQUIRE(off.enable());
  REQUIRE(untouched.enable());
  // At rest with a following error: feedback and gravity only, identical with and without.
  DecoupledInput rest = movingInput(0.0, home, Vector6d::Zero());
  rest.desired_lengths.array() += 1e-6;
  const Vector6d f_on = on.update(rest).force;
  CHECK(on.frictionFeedForward().norm() == 0.0);
  CHECK((f_on - off.update(rest).force).norm() < 1e-9);
  // Disabled (by flag, with constants set, or by default): moving setpoints give the same
  // command bit for bit, and no friction term.
  DecoupledParams flagged = lawParams(1.0);
  flagged.friction_feed_forward.enabled = false;
  DecoupledController flag_off(flagged);
  REQUIRE(flag_off.enable());
  flag_off.update(rest);
  untouched.update(rest);
  for (int i = 1; i <= 20; ++i) {
    const Pose p = retract(home, 1e-3 * i * kTwist);
    const DecoupledInput in = movingInput(1e-3 * i, p, kTwist);
    const Vector6d a = untouched.update(in).force, b = flag_off.update(in).force;
    CHECK(a == b);
    CHECK(flag_off.frictionFeedForward().norm() == 0.0);
  }
}

TEST_CASE("Friction feed-forward: the optional inertial term is m J_a a", "[control][friction]") {
  DecoupledParams p = lawParams(0.0);
  p.friction_feed_forward.enabled = true;
  p.friction_feed_forward.reflected_mass = 50;
  DecoupledController c(p);
  REQUIRE(c.enable());
  DecoupledInput in = movingInput(0.0, plant::example::home(), Vector6d::Zero());
  in.desired_acceleration << 0.02, 0, -0.01, 0, 0.01, 0;
  c.update(in);
  const Vector6d want =
      50 * lengthJacobian(plant::example::actuators(), in.pose) * in.desired_acceleration;
  CHECK(want.norm() > 0.5);
  CHECK((c.frictionFeedForward() - want).norm() < 1e-9 * want.norm());
}

TEST_CASE("Friction feed-forward: bad constants are rejected by name", "[control][friction]") {
  auto rejects = [](auto edit, const std::string& field) {
    DecoupledParams p = lawParams(1.0);
    edit(p.friction_feed_forward);
    try {
      DecoupledController c(p);
      FAIL("accepted a bad " << field);
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find(field) != std::string::npos);
    }
  };
  rejects([](FrictionFeedForward& f) { f.viscous = -1; }, "friction_feed_forward.viscous");
  rejects([](FrictionFeedForward& f) { f.coulomb = NAN; }, "friction_feed_forward.coulomb");
  rejects([](FrictionFeedForward& f) { f.coulomb_velocity = 0; },
          "friction_feed_forward.coulomb_velocity");
  rejects([](FrictionFeedForward& f) { f.reflected_mass = -5; },
          "friction_feed_forward.reflected_mass");
}

TEST_CASE("Friction feed-forward: closed loop on a moving setpoint, exact and 30 % off beat none",
          "[control][friction][closed-loop]") {
  // The setpoint sweeps kTwist's direction with a smooth rest-to-rest profile over 0.6 s.
  auto worst = [](double scale) {
    plant::PlantParams pp = plant::example::params();
    plant::Plant sim(pp);
    DecoupledController c(lawParams(scale));
    REQUIRE(c.enable());
    const double T = 0.6, dt = 1e-3;
    double e_max = 0;
    for (int i = 0; i < 800; ++i) {
      const double t = std::min(i * dt, T) / T;
      const double s =
          T * (t - std::sin(2 * M_PI * t) / (2 * M_PI));  // distance in "kTwist seconds"
      const double sdot = 1 - std::cos(2 * M_PI * t);
      const double sddot = (i * dt < T) ? 2 * M_PI / T * std::sin(2 * M_PI * t) : 0.0;
      const Pose want = retract(pp.initial_pose, s * kTwist);
      const plant::SensorReading r = sim.readSensors();
      DecoupledInput in = test::inputFrom(r, sim.truePose());
      in.desired_lengths = legLengths(pp.sensors, want);
      in.desired_rates = lengthJacobian(pp.sensors, want) * (sdot * kTwist);
      in.desired_acceleration = sddot * kTwist;
      e_max = std::max(e_max, difference(in.pose, want).head<3>().norm());  // same instant
      const ActuatorCommand cmd = c.update(in);
      sim.step(cmd.force, dt);
    }
    CHECK(c.state() == ControllerState::Enabled);
    return e_max;
  };
  const double none = worst(0.0), exact = worst(1.0), low = worst(0.7), high = worst(1.3);
  INFO("worst position error m: none " << none << " exact " << exact << " x0.7 " << low << " x1.3 "
                                       << high);
  CHECK(none > 1e-7);  // the friction is visible without the feed-forward
  CHECK(exact < 0.5 * none);
  CHECK(low < none);
  CHECK(high < none);
  CHECK(exact < low);
  CHECK(exact < high);
}
