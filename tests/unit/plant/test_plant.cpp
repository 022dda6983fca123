// The simulated hexapod: statics, energy, compliance, servo lag, sensors, faults.
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/kinematics/statics.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod;
using namespace hexapod::plant;

namespace {

PlantParams exampleParams() { return example::params(); }

}  // namespace

TEST_CASE("Plant at rest with the holding forces stays still", "[plant]") {
  for (double elevation_deg : {90.0, 30.0, 0.0}) {
    PlantParams p = exampleParams();
    p.elevation = elevation_deg * M_PI / 180;
    p.initial_pose = retract(example::home(),
                             (Vector6d() << 0.03, -0.02, 0.01, 0.004, -0.003, 0.002).finished());
    Plant sim(p);
    const Vector6d hold = sim.holdingForces(p.initial_pose);
    // Cross-check against the kinematics library's statics.
    CHECK((hold - legForcesHoldingPayload(p.actuators, p.initial_pose, p.payload, sim.gravity()))
              .norm() < 1e-6 * hold.norm());
    for (int i = 0; i < 500; ++i) sim.step(hold, 1e-3);
    const Vector6d d = difference(sim.truePose(), p.initial_pose);
    CHECK(d.head<3>().norm() < 1e-10);
    CHECK(d.tail<3>().norm() < 1e-10);
    CHECK(sim.trueTwist().norm() < 1e-9);
    CHECK(sim.time() == Approx(0.5));
  }
}

TEST_CASE("Spring deflection equals F / k: the motor encoder reads length + F/k", "[plant]") {
  for (double k : {2e8, 2e7}) {
    PlantParams p = exampleParams();
    p.actuator.stiffness = k;
    p.actuator.encoder_resolution = 0;
    Plant sim(p);
    const Vector6d hold = sim.holdingForces(p.initial_pose);
    sim.step(hold, 1e-3);
    const Vector6d deflection = sim.motorPositions() - sim.actuatorLengths();
    for (int n = 0; n < 6; ++n) CHECK(deflection(n) == Approx(hold(n) / k).epsilon(1e-6));
    CHECK((sim.legForces() - hold).norm() < 1e-3);
    // ~48 um per leg for the 5000 kg payload on the stiff legs.
    if (k == 2e8) CHECK(deflection(0) == Approx(4.8e-5).epsilon(0.01));
  }
}

TEST_CASE("Energy is conserved without losses and decreases with damping", "[plant]") {
  PlantParams p = exampleParams();
  p.actuator.damping = 0;
  p.actuator.viscous_friction = 0;
  p.actuator.coulomb_friction = 0;
  Plant sim(p);
  const Vector6d hold = sim.holdingForces(p.initial_pose);
  Vector6d kick = hold;
  kick(0) += 2000;
  kick(3) -= 1500;
  for (int i = 0; i < 5; ++i) sim.step(kick, 1e-3);
  sim.setBrake(true);  // motors locked: payload + springs is conservative
  const double e0 = sim.energy();
  const Pose moved = sim.truePose();
  CHECK(difference(moved, p.initial_pose).norm() > 1e-8);  // it did move
  for (int i = 0; i < 500; ++i) sim.step(hold, 1e-3);
  CHECK(std::abs(sim.energy() - e0) < 1e-6 * std::abs(e0) + 1e-6);

  PlantParams pd = exampleParams();
  Plant damped(pd);
  for (int i = 0; i < 5; ++i) damped.step(kick, 1e-3);
  damped.setBrake(true);
  double last = damped.energy();
  for (int i = 0; i < 100; ++i) {
    damped.step(hold, 1e-3);
    CHECK(damped.energy() <= last + 1e-9);
    last = damped.energy();
  }
}

TEST_CASE("Servo lag is first order and the drive saturates", "[plant]") {
  PlantParams p = exampleParams();
  p.actuator.servo_time_constant = 1e-3;
  Plant sim(p);
  const Vector6d hold = sim.holdingForces(p.initial_pose);
  Vector6d cmd = hold;
  cmd(2) += 1000;
  sim.step(cmd, 1e-3);  // one time constant
  CHECK(sim.driveForces()(2) - hold(2) == Approx(1000 * (1 - std::exp(-1.0))).epsilon(1e-4));
  cmd(2) = 1e9;
  for (int i = 0; i < 20; ++i) sim.step(cmd, 1e-3);
  CHECK(sim.driveForces()(2) == Approx(p.actuator.force_limit).epsilon(1e-6));
}

TEST_CASE("Sensors: 5 nm quantisation, systematic error, noise, determinism", "[plant]") {
  PlantParams p = exampleParams();
  Plant ideal(p);
  const SensorReading r = ideal.readSensors();
  const Vector6d truth = ideal.trueSensorLengths();
  CHECK(r.allOk());
  for (int n = 0; n < 6; ++n) {
    const double quanta = r.lengths(n) / 5e-9;
    CHECK(std::abs(quanta - std::round(quanta)) < 1e-3);
    CHECK(std::abs(r.lengths(n) - truth(n)) <= 2.5e-9 + 1e-15);
  }
  CHECK(ideal.readSensors().sequence == r.sequence + 1);

  p.sensor.systematic_half_range = 3e-6;
  p.sensor.noise_sigma = 20e-9;
  p.sensor.seed = 42;
  Plant a(p), b(p);
  CHECK(a.systematicErrors() == b.systematicErrors());
  CHECK(a.systematicErrors().cwiseAbs().maxCoeff() <= 3e-6);
  CHECK(a.systematicErrors().cwiseAbs().maxCoeff() > 1e-7);
  Vector6d mean = Vector6d::Zero(), sq = Vector6d::Zero();
  const int N = 4000;
  for (int i = 0; i < N; ++i) {
    const SensorReading ra = a.readSensors(), rb = b.readSensors();
    CHECK(ra.lengths == rb.lengths);  // same seed, same draws
    const Vector6d e = ra.lengths - a.trueSensorLengths() - a.systematicErrors();
    mean += e / N;
    sq += e.cwiseProduct(e) / N;
  }
  for (int n = 0; n < 6; ++n) {
    CHECK(std::abs(mean(n)) < 3e-9);
    CHECK(std::sqrt(sq(n)) == Approx(std::sqrt(20e-9 * 20e-9 + 5e-9 * 5e-9 / 12)).epsilon(0.1));
  }
  p.sensor.seed = 43;
  Plant c(p);
  CHECK(c.systematicErrors() != a.systematicErrors());
}

TEST_CASE("Sensor faults: stuck, dropped, jump", "[plant][fault]") {
  Plant sim(exampleParams());
  const Vector6d hold = sim.holdingForces(sim.params().initial_pose);
  sim.injectSensorFault(1, SensorFault::Stuck);
  sim.injectSensorFault(2, SensorFault::Dropped);
  sim.injectSensorFault(3, SensorFault::Jump, 1e-4);
  const SensorReading before = sim.readSensors();
  Vector6d push = hold;
  push.array() += 500;  // the platform rises
  for (int i = 0; i < 50; ++i) sim.step(push, 1e-3);
  const SensorReading after = sim.readSensors();
  const Vector6d truth = sim.trueSensorLengths();
  CHECK(after.lengths(1) == before.lengths(1));         // stuck
  CHECK(std::abs(truth(1) - after.lengths(1)) > 1e-7);  // although the sensor moved
  CHECK(after.status[1] == kStatusOk);                  // silently
  CHECK(std::isnan(after.lengths(2)));
  CHECK(after.status[2] == kStatusNoSignal);
  CHECK_FALSE(after.allOk());
  CHECK(after.lengths(3) - truth(3) == Approx(1e-4).margin(3e-9));
  CHECK(std::abs(after.lengths(0) - truth(0)) <= 2.5e-9 + 1e-15);
  sim.clearFaults();
  const SensorReading cleared = sim.readSensors();
  CHECK(cleared.allOk());
  CHECK(std::abs(cleared.lengths(3) - truth(3)) <= 2.5e-9 + 1e-15);
  CHECK_THROWS_AS(sim.injectSensorFault(6, SensorFault::Stuck), std::out_of_range);
}

TEST_CASE("Actuator faults: dead drive drops its load, saturated drive pushes", "[plant][fault]") {
  Plant sim(exampleParams());
  const Vector6d hold = sim.holdingForces(sim.params().initial_pose);
  sim.injectActuatorFault(0, ActuatorFault::Dead);
  sim.injectActuatorFault(4, ActuatorFault::Saturated, -1e9);  // clamped to the limit
  sim.step(hold, 1e-3);
  CHECK(sim.driveForces()(0) == 0);
  CHECK(sim.driveForces()(4) == -sim.params().actuator.force_limit);
  for (int i = 0; i < 50; ++i) sim.step(hold, 1e-3);
  CHECK(difference(sim.truePose(), sim.params().initial_pose).head<3>().norm() > 1e-4);
}

TEST_CASE("Brake locks the motors", "[plant]") {
  Plant sim(exampleParams());
  const Vector6d m0 = sim.motorPositions();
  sim.setBrake(true);
  sim.step(Vector6d::Zero(), 0.1);  // zero force commanded: the brake holds
  CHECK((sim.motorPositions() - m0).norm() == 0);
  // The payload only sags within the springs' play (um, not mm).
  CHECK(difference(sim.truePose(), sim.params().initial_pose).head<3>().norm() < 1e-4);
}

TEST_CASE("PlantParams validation names the field", "[plant]") {
  PlantParams p = exampleParams();
  p.payload.mass = 0;
  CHECK_THROWS_WITH(Plant(p), Catch::Contains("payload.mass"));
  p = exampleParams();
  p.substep = 1e-3;
  CHECK_THROWS_WITH(Plant(p), Catch::Contains("substep"));
  p = exampleParams();
  p.actuator.servo_time_constant = -1;
  CHECK_THROWS_WITH(Plant(p), Catch::Contains("servo_time_constant"));
}

TEST_CASE("Partial drive, fixed saturation force, per-channel clear", "[plant][fault]") {
  Plant sim(exampleParams());
  const Vector6d hold = sim.holdingForces(sim.params().initial_pose);
  for (int i = 0; i < 20; ++i) sim.step(hold, 1e-3);  // the servo lag settles on `hold`
  sim.injectActuatorFault(2, ActuatorFault::Partial, 0.5);
  sim.injectActuatorFault(3, ActuatorFault::Saturated, 1234.0);
  CHECK(sim.driveForces()(2) == Approx(0.5 * hold(2)).epsilon(1e-3));
  CHECK(sim.driveForces()(3) == 1234.0);
  CHECK(sim.driveForces()(1) == Approx(hold(1)).epsilon(1e-3));
  sim.clearFaults(2);
  CHECK(sim.actuatorFault(2) == ActuatorFault::None);
  CHECK(sim.actuatorFault(3) == ActuatorFault::Saturated);  // only the channel named
  CHECK(sim.driveForces()(2) == Approx(hold(2)).epsilon(1e-3));
  CHECK_THROWS_AS(sim.injectActuatorFault(0, ActuatorFault::Partial, 1.5), std::invalid_argument);
  CHECK_THROWS_AS(sim.clearFaults(6), std::out_of_range);
}

TEST_CASE("Sensor noise and drift faults", "[plant][fault]") {
  PlantParams p = exampleParams();
  p.sensor.noise_sigma = 0;
  Plant sim(p);
  const Vector6d hold = sim.holdingForces(p.initial_pose);
  sim.setBrake(true);
  sim.injectSensorFault(1, SensorFault::Noise, 1e-6);
  sim.injectSensorFault(4, SensorFault::Drift, 1e-5);  // 10 um/s
  const Vector6d truth = sim.trueSensorLengths() + sim.systematicErrors();
  double sum2 = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    sim.step(hold, 1e-3);
    const SensorReading r = sim.readSensors();
    CHECK(r.allOk());  // both faults are invisible in the status
    sum2 += (r.lengths(1) - truth(1)) * (r.lengths(1) - truth(1));
    CHECK(std::abs(r.lengths(0) - truth(0)) <= 1e-8);
  }
  CHECK(std::sqrt(sum2 / n) == Approx(1e-6).epsilon(0.1));
  const SensorReading last = sim.readSensors();
  CHECK(last.lengths(4) - truth(4) == Approx(2.0 * 1e-5).epsilon(0.01));  // 2 s at 10 um/s
  sim.clearFaults(4);
  CHECK(std::abs(sim.readSensors().lengths(4) - truth(4)) <= 1e-8);
  CHECK(sim.sensorFault(1) == SensorFault::Noise);
  CHECK_THROWS_AS(sim.injectSensorFault(1, SensorFault::Noise, -1), std::invalid_argument);
}
