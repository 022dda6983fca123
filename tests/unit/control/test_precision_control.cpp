// Issue 17 in the control math: the live elevation (TelescopeFollower, setGravity), the
// estimator's thermal correction, the compliance-corrected conventional law; and that the
// pieces the 1 kHz path gains allocate nothing.
#include "../support/allocation_counter.hpp"
#include "example_law.hpp"
#include "hexapod/control/conventional.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/control/telescope_follower.hpp"
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/example_geometry.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/tcs/compensation.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod;

namespace {
constexpr double kDeg = M_PI / 180;

ThermalModel invarSensors() {
  ThermalModel m;
  m.sensor_mount_expansion = 1.2e-6;
  m.sensor_bar_expansion = 1.2e-6;
  return m;
}

control::EstimatorParams estimatorParams() {
  control::EstimatorParams p;
  p.sensors = makeGeneralGeometry(plant::example::sensors());
  p.workspace.home = plant::example::home();
  p.workspace.translation_half_range = Eigen::Vector3d::Constant(0.2);
  p.workspace.max_rotation = 10 * kDeg;
  p.thermal = invarSensors();
  return p;
}
}  // namespace

TEST_CASE("TelescopeFollower: ramps between 20 Hz samples, holds and reports a lost stream",
          "[control][precision]") {
  control::TelescopeFollowerParams p;
  p.initial_elevation = 90 * kDeg;
  control::TelescopeFollower f(p);
  CHECK(f.update(0) == Approx(90 * kDeg));
  CHECK(f.stale());
  CHECK(!f.received());
  // A slew at 2 deg/s sampled at 20 Hz: the output follows within the extrapolation error
  // (zero at constant rate) and never steps by more than max_rate dt.
  const double rate = -2 * kDeg;
  double prev = f.elevation(), worst = 0, max_step = 0;
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * 1e-3;
    if (k % 50 == 0) f.onSample(90 * kDeg + rate * t, t);
    const double e = f.update(t);
    if (t > 0.2) worst = std::max(worst, std::abs(e - (90 * kDeg + rate * t)));
    max_step = std::max(max_step, std::abs(e - prev));
    prev = e;
  }
  CHECK(!f.stale());
  CHECK(worst < 1e-9);
  CHECK(max_step <= p.max_rate * 1e-3 + 1e-12);
  // The stream stops at t = 10 s: extrapolates for max_extrapolation, then holds the last
  // sample's value (ramping back to it), stale after stale_after.
  const double last = f.lastSample();
  for (int k = 10001; k <= 12000; ++k) f.update(k * 1e-3);
  CHECK(f.stale());
  CHECK(f.age() == Approx(2.0));
  CHECK(f.elevation() == Approx(last).margin(1e-12));
  CHECK((f.gravity() - gravityAtElevation(last)).norm() < 1e-12);
  // Older or non-finite samples are ignored.
  f.onSample(NAN, 13);
  f.onSample(0.3, 5);
  CHECK(f.lastSample() == last);
  // A second sample with the last one's stamp (two in one tick of a coarse clock): the newer.
  f.onSample(1.25, 14);
  f.onSample(1.5, 14);
  CHECK(f.lastSample() == 1.5);
  p.max_rate = 0;
  CHECK_THROWS_WITH(control::TelescopeFollower(p), Catch::Contains("max_rate"));
}

TEST_CASE("the laws' gravity feed-forward follows setGravity", "[control][precision]") {
  control::DecoupledController law(test::exampleWeightedLaw());
  plant::PlantParams pp = plant::example::params();
  plant::Plant sim(pp);
  control::DecoupledInput in = test::inputFrom(sim.readSensors(), sim.truePose());
  in.desired_lengths = in.measured_lengths;
  REQUIRE(law.enable());
  law.update(in);
  const Vector6d ff90 = law.feedForward();
  law.setGravity(gravityAtElevation(20 * kDeg));
  in.now = in.sensor_time = in.setpoint_time = in.now + 1e-3;
  law.update(in);
  const Vector6d want = legForcesHoldingPayload(pp.actuators, sim.truePose(), pp.payload,
                                                gravityAtElevation(20 * kDeg));
  CHECK((law.feedForward() - want).norm() < 1e-6);
  CHECK((law.feedForward() - ff90).norm() > 1e3);
  law.setGravity(Eigen::Vector3d::Constant(NAN));  // ignored
  CHECK(law.params().gravity.allFinite());
}

TEST_CASE("the estimator corrects each sensor for its bar's temperature and the mounts",
          "[control][precision]") {
  const control::EstimatorParams p = estimatorParams();
  const ThermalModel m = p.thermal;
  Temperatures t = Temperatures::uniform(m.reference_temperature - 10);
  t.sensor_bars << -9, -10, -11, -8, -12, -10;
  t.sensor_bars.array() += m.reference_temperature;
  Vector6d d;
  d << 0.02, -0.01, 0.03, 0.01, 0.02, -0.01;
  const Pose truth = retract(plant::example::home(), d);
  const Vector6d read = thermalSensorReadings(m, p.sensors.legs, truth, t);
  control::PoseEstimator plain(p), corrected(p);
  corrected.setTemperatures(t.sensor_bars, t.structure);
  CHECK(corrected.correcting());
  const std::array<int, 6> ok{};
  // Uncorrected: the bars' ~17 um shows in the pose.
  const auto& e0 = plain.estimate(read, ok);
  REQUIRE(e0.valid);
  CHECK(difference(e0.pose, truth).head<3>().norm() > 10e-6);
  // Corrected: sub-nanometre from the first (global) sample on, tracked after it.
  for (int k = 0; k < 3; ++k) {
    const auto& e = corrected.estimate(read, ok);
    REQUIRE(e.valid);
    CHECK(difference(e.pose, truth).head<3>().norm() < 1e-9);
  }
  CHECK((corrected.correctedLengths() - legLengths(p.sensors.legs, truth)).cwiseAbs().maxCoeff() <
        1e-10);
  corrected.setTemperatures(Vector6d::Constant(NAN), 0);
  CHECK(!corrected.correcting());
}

TEST_CASE("corrected conventional law: targets move by (f - f_cal) / k_nominal",
          "[control][precision]") {
  control::ConventionalParams cp;
  cp.actuators = plant::example::actuators();
  cp.payload = plant::example::payload();
  cp.gravity = gravityAtElevation(30 * kDeg);
  cp.pid = control::pidFromBandwidth(1e5, 4.0, 2e4);
  const Pose home = plant::example::home();
  const Vector6d f_cal =
      legForcesHoldingPayload(cp.actuators, home, cp.payload, gravityAtElevation(M_PI / 2));
  const Vector6d f30 = legForcesHoldingPayload(cp.actuators, home, cp.payload, cp.gravity);
  cp.compliance.enabled = true;
  cp.compliance.nominal_stiffness = 1.8e8;
  cp.compliance.zero_load = f_cal;
  control::ConventionalController law(cp);
  control::ConventionalInput in;
  in.now = in.sample_time = in.setpoint_time = 0;
  in.motor_lengths = legLengths(cp.actuators, home);
  in.encoders_ok = true;
  in.desired_pose = home;
  REQUIRE(law.enable());
  law.update(in);
  CHECK((law.lengthError() - (f30 - f_cal) / 1.8e8).norm() < 1e-12);
  cp.compliance.nominal_stiffness = -1;
  CHECK_THROWS_WITH(control::ConventionalController(cp), Catch::Contains("nominal_stiffness"));
}

TEST_CASE("issue 17's 1 kHz pieces allocate nothing", "[alloc][control][precision]") {
  control::TelescopeFollower f(control::TelescopeFollowerParams{});
  tcs::Compensation comp(tcs::CompensationParams{});
  control::PoseEstimator est(estimatorParams());
  const ThermalModel m = invarSensors();
  const Temperatures t = Temperatures::uniform(m.reference_temperature - 3);
  est.setTemperatures(t.sensor_bars, t.structure);
  const LegSet s = plant::example::sensors();
  const Vector6d read = thermalSensorReadings(m, s, plant::example::home(), t);
  const std::array<int, 6> ok{};
  est.estimate(read, ok);  // the global solve at start-up may allocate; tracking may not
  double sink = 0;
  const long made = test::allocationsDuring([&] {
    for (int k = 0; k < 200; ++k) {
      const double now = k * 1e-3;
      if (k % 50 == 0) f.onSample(1.0 + 1e-3 * now, now);
      sink += f.update(now);
      sink += comp.update(now, f.elevation(), 290, k > 100).norm();
      Vector6d l = read;
      correctSensorLengths(m, s, plant::example::home(), t.sensor_bars, t.structure, l);
      sink += l(0);
      sink += est.estimate(read, ok).valid ? 1 : 0;
    }
  });
  CHECK(made == 0);
  CHECK(std::isfinite(sink));
}
