// The telescope around the simulated hexapod (issue 17): elevation, thermal growth of each
// part, the estimator's correction of the sensor readings, the wind spectrum and the
// Cramer-Rao bound of the pose.
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/plant/wind.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace hexapod;

namespace {

ThermalModel steelInvar() { return plant::example::thermal(); }

plant::PlantParams params() {
  plant::PlantParams p = plant::example::params();
  p.sensor.resolution = 0;  // exact readings for the model checks
  p.thermal = steelInvar();
  return p;
}

Pose offHome() {
  Vector6d d;
  d << 0.03, -0.02, 0.01, 0.02, -0.01, 0.03;
  return retract(plant::example::home(), d);
}

}  // namespace

TEST_CASE("the plant's gravity follows the elevation", "[plant][precision]") {
  plant::Plant sim(params());
  CHECK((sim.gravity() - gravityAtElevation(M_PI / 2)).norm() < 1e-12);
  const Vector6d f90 = sim.holdingForces(plant::example::home());
  sim.setElevation(20 * M_PI / 180);
  CHECK(sim.elevation() == Approx(20 * M_PI / 180));
  CHECK((sim.gravity() - gravityAtElevation(20 * M_PI / 180)).norm() < 1e-12);
  const Vector6d f20 = sim.holdingForces(plant::example::home());
  CHECK((f20 - f90).norm() > 1e3);  // N: the load moves between the legs
  sim.setElevation(NAN);            // ignored
  CHECK(sim.elevation() == Approx(20 * M_PI / 180));
}

TEST_CASE("thermal growth: actuators push by k alpha L dT, bars read short, joints move",
          "[plant][precision]") {
  plant::Plant sim(params());
  const ThermalModel m = steelInvar();
  const Vector6d f0 = sim.legForces();
  const Vector6d L0 = legLengths(plant::example::actuators(), plant::example::home());
  const double k = sim.params().actuator.stiffness;
  Temperatures t = Temperatures::uniform(m.reference_temperature);
  t.actuators(2) -= 10;  // one actuator 10 K colder: its natural length shrinks
  sim.setTemperatures(t);
  const Vector6d df = sim.legForces() - f0;
  CHECK(sim.actuatorGrowth()(2) == Approx(-1.2e-5 * L0(2) * 10));
  CHECK(df(2) == Approx(k * sim.actuatorGrowth()(2)).epsilon(1e-9));
  CHECK(std::abs(df(0)) < 1e-6);

  // Bars 10 K colder: the scale shrinks, the reading grows by alpha L 10 K (~17 um).
  t = Temperatures::uniform(m.reference_temperature);
  t.sensor_bars.array() -= 10;
  sim.setTemperatures(t);
  const Vector6d truth = sim.trueSensorLengths();
  const Vector6d read = sim.readSensors().lengths;
  for (int n = 0; n < 6; ++n) CHECK(read(n) - truth(n) == Approx(1.2e-6 * 10 * truth(n)));
  CHECK((read - truth).maxCoeff() > 15e-6);

  // Structure 10 K colder: actuator joints move in by 1.2e-4 of their radius, sensor mounts
  // by 1.2e-5; z stays.
  t = Temperatures::uniform(m.reference_temperature - 10);
  sim.setTemperatures(t);
  const LegSet a0 = plant::example::actuators();
  CHECK(sim.actuatorLegs().base[0].head<2>().norm() ==
        Approx(a0.base[0].head<2>().norm() * (1 - 1.2e-4)));
  CHECK(sim.sensorLegs().platform[3].head<2>().norm() ==
        Approx(plant::example::sensors().platform[3].head<2>().norm() * (1 - 1.2e-5)));
  CHECK(sim.actuatorLegs().base[0].z() == a0.base[0].z());
}

TEST_CASE("the estimator's correction undoes bar and mount growth at any pose",
          "[kinematics][precision]") {
  const ThermalModel m = steelInvar();
  const LegSet s = plant::example::sensors();
  Temperatures t = Temperatures::uniform(m.reference_temperature - 10);
  t.sensor_bars << -9, -10, -11, -8, -12, -10;
  t.sensor_bars.array() += m.reference_temperature;
  for (const Pose& pose : {plant::example::home(), offHome()}) {
    const Vector6d nominal = legLengths(s, pose);
    Vector6d l = thermalSensorReadings(m, s, pose, t);
    CHECK((l - nominal).cwiseAbs().maxCoeff() > 10e-6);
    correctSensorLengths(m, s, pose, t.sensor_bars, t.structure, l);
    CHECK((l - nominal).cwiseAbs().maxCoeff() < 1e-10);
    // Linearised about a pose 10 um / 10 urad away (a tracked prior is far closer): still
    // far below a nanometre.
    Vector6d l2 = thermalSensorReadings(m, s, pose, t);
    Vector6d d;
    d << 1e-5, 0, 0, 0, 1e-5, 0;
    correctSensorLengths(m, s, retract(pose, d), t.sensor_bars, t.structure, l2);
    CHECK((l2 - nominal).cwiseAbs().maxCoeff() < 2e-10);
  }
  // The plant reads what the model says.
  plant::Plant sim(params());
  sim.reset(offHome());
  sim.setTemperatures(t);
  const Vector6d read = sim.readSensors().lengths;
  CHECK((read - thermalSensorReadings(m, s, offHome(), t)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("thermal and wind parameters are validated, naming the field", "[plant][precision]") {
  ThermalModel m = steelInvar();
  m.sensor_bar_expansion = 2e-3;
  CHECK_THROWS_WITH(validate(m), Catch::Contains("sensor_bar_expansion"));
  m = steelInvar();
  m.reference_temperature = -1;
  CHECK_THROWS_WITH(validate(m), Catch::Contains("reference_temperature"));
  plant::PlantParams p = params();
  p.thermal.temperature_error = NAN;
  CHECK_THROWS_WITH(plant::Plant(p), Catch::Contains("PlantParams.thermal"));
  WindSpectrum w;
  w.force_rms = Eigen::Vector3d(1, -1, 0);
  CHECK_THROWS_WITH(validate(w), Catch::Contains("force_rms"));
  w = WindSpectrum{};
  w.max_frequency = w.min_frequency;
  CHECK_THROWS_WITH(validate(w), Catch::Contains("max_frequency"));
}

TEST_CASE("wind: the configured rms, the von Karman shape, deterministic for a seed",
          "[plant][precision]") {
  WindSpectrum w;
  w.force_rms = Eigen::Vector3d(15, 10, 5);
  w.torque_rms = Eigen::Vector3d(5, 5, 2);
  const plant::WindGenerator a(w, 7), b(w, 7), c(w, 8);
  CHECK((a.wrench(12.345) - b.wrench(12.345)).norm() == 0);
  CHECK((a.wrench(12.345) - c.wrench(12.345)).norm() > 0);
  // rms over a long window (many periods of the lowest band): within 15 % of the target.
  Vector6d sum2 = Vector6d::Zero();
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const Vector6d x = a.wrench(0.05 * k);  // 2000 s
    sum2 += x.cwiseProduct(x);
  }
  const Vector6d rms = (sum2 / n).cwiseSqrt();
  for (int i = 0; i < 6; ++i) CHECK(rms(i) == Approx(a.rms()(i)).epsilon(0.15));
  // The shape integrates to 1 and falls as f^-5/3 far above U / L.
  double integral = 0;
  for (double f = 1e-5; f < 1e3; f *= 1.001) integral += vonKarmanShape(f, 5, 20) * f * 0.001;
  CHECK(integral == Approx(1.0).epsilon(0.01));
  const double slope =
      std::log(vonKarmanShape(20, 5, 20) / vonKarmanShape(10, 5, 20)) / std::log(2.0);
  CHECK(slope == Approx(-5.0 / 3.0).epsilon(0.01));
  CHECK_THROWS(plant::WindGenerator(w, 1, 4));
}

TEST_CASE("wind acts on the payload: an external force accelerates it", "[plant][precision]") {
  plant::PlantParams p = params();
  plant::Plant sim(p);
  const Vector6d hold = sim.holdingForces(plant::example::home());
  Vector6d wrench = Vector6d::Zero();
  wrench(0) = 5000;  // N along x
  sim.setDisturbance(wrench);
  sim.setBrake(true);
  for (int k = 0; k < 20; ++k) sim.step(hold, 1e-3);
  CHECK(sim.truePose().position.x() - plant::example::home().position.x() > 1e-7);
  sim.setDisturbance(Vector6d::Constant(NAN));
  CHECK(sim.disturbance().norm() == 0);
}

TEST_CASE("the Cramer-Rao bound: sigma^2 J^-1 J^-T, met by the linearised estimator",
          "[kinematics][precision]") {
  const LegSet s = plant::example::sensors();
  const Pose pose = offHome();
  const double sigma = 5e-9;
  const Matrix6d B = poseCovarianceBound(s, pose, sigma);
  CHECK((B - B.transpose()).norm() < 1e-30);
  CHECK(poseCovarianceBound(s, pose, 2 * sigma).isApprox(4 * B));
  // Monte Carlo of the exact linear inverse: its covariance is the bound.
  const Matrix6d Ji = lengthJacobian(s, pose).inverse();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd(0, sigma);
  Matrix6d C = Matrix6d::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    Vector6d e;
    for (int i = 0; i < 6; ++i) e(i) = nd(rng);
    const Vector6d x = Ji * e;
    C += x * x.transpose();
  }
  C /= n;
  for (int i = 0; i < 6; ++i) CHECK(std::sqrt(C(i, i)) == Approx(std::sqrt(B(i, i))).epsilon(0.03));
}
