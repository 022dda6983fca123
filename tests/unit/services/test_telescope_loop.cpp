// The services' per-cycle classes following the telescope (issue 17), as one lockstep loop:
// TelescopeState at 20 Hz turns the plant's gravity and the controller's feed-forward
// together (control::TelescopeFollower in both), the sensor-bar probes travel with the sensor
// samples and the estimator corrects for them; the controller holds and reports the last
// elevation when the stream stops.
#include "loop_fixture.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace hexapod;
using hexapod::test::Loop;
using hexapod::test::LoopOptions;

namespace {

constexpr double kDeg = M_PI / 180;

msg::TelescopeState telescopeState(double elevation, double temperature, std::uint64_t seq) {
  msg::TelescopeState s;
  s.header().source_seq(seq);
  s.elevation_rad(elevation);
  s.structure_temperature_k(temperature);
  s.ambient_temperature_k(temperature);
  return s;
}

/// m, the true pose's origin from home.
double poseError(Loop& loop) {
  return (loop.sim.plant().truePose().position - loop.pp.initial_pose.position).norm();
}

/// Runs the loop holding home for `seconds` with the telescope at elevation(t) and
/// temperature(t) sent every 50 ms; returns the largest pose error after `settle` s.
template <class E, class T>
double run(Loop& loop, double seconds, double settle, E elevation, T temperature,
           std::uint64_t& seq) {
  double worst = 0;
  const int n = static_cast<int>(std::lround(seconds * 1000));
  for (int k = 0; k < n; ++k) {
    const double t = 1e-3 * k;
    if (k % 50 == 0) loop.telescope(telescopeState(elevation(t), temperature(t), ++seq));
    loop.step();
    if (t >= settle) worst = std::max(worst, poseError(loop));
  }
  return worst;
}

/// 90 -> 80 deg from t = 0.5 s at 2 deg/s, accelerating and braking at 1 deg/s^2 (a
/// telescope's mount: 2 s to full rate), 7 s in all.
double slew(double t) {
  const double s = std::clamp(t - 0.5, 0.0, 7.0);
  double d = 0;  // deg travelled
  if (s < 2)
    d = 0.5 * s * s;
  else if (s < 5)
    d = 2 + 2 * (s - 2);
  else
    d = 10 - 0.5 * (7 - s) * (7 - s);
  return (90 - d) * kDeg;
}

ThermalModel invarBars() { return plant::example::thermal(); }

}  // namespace

TEST_CASE("services loop: a 2 deg/s slew turns the plant's gravity and the feed-forward together",
          "[services][telescope]") {
  LoopOptions o;
  o.telescope = control::TelescopeFollowerParams{};
  Loop live(o);
  Loop fixed;                      // the feed-forward stays at the zenith while the plant slews
  for (int k = 0; k < 500; ++k) {  // settled on home at the zenith
    live.step();
    fixed.step();
  }
  std::uint64_t a = 0, b = 0;
  const auto cold = [](double) { return 293.15; };
  const double err_live = run(live, 9.0, 0.0, slew, cold, a);
  // The fixed law's plant must slew too: its simulator follows the same stream.
  double err_fixed = 0;
  for (int k = 0; k < 9000; ++k) {
    if (k % 50 == 0) fixed.sim.onTelescope(telescopeState(slew(1e-3 * k), 293.15, ++b));
    fixed.step();
    err_fixed = std::max(err_fixed, poseError(fixed));
  }
  INFO("pose error: live feed-forward " << err_live * 1e9 << " nm, fixed " << err_fixed * 1e9
                                        << " nm");
  CHECK(live.sim.plant().elevation() == Approx(80 * kDeg).margin(1e-9));
  CHECK(live.sim.truth().elevation_rad() == Approx(80 * kDeg).margin(1e-9));
  REQUIRE(live.controller.telescope());
  CHECK(live.controller.telescope()->elevation() == Approx(80 * kDeg).margin(1e-9));
  CHECK(err_live < 1e-7);            // the 0.1 um through the slew
  CHECK(err_fixed > 10 * err_live);  // the live elevation is what does it
  CHECK(std::string(live.controller_health.text).find("elevation 80.00 deg live") !=
        std::string::npos);
}

TEST_CASE("services loop: the TelescopeState stream stops, the controller holds and says so",
          "[services][telescope]") {
  LoopOptions o;
  o.telescope = control::TelescopeFollowerParams{};
  Loop loop(o);
  std::uint64_t seq = 0;
  const auto t0 = [](double) { return 293.15; };
  run(
      loop, 3.0, 0.0, [](double t) { return (90 - 2 * t) * kDeg; }, t0, seq);  // still slewing
  const double last = loop.controller.telescope()->lastSample();
  for (int k = 0; k < 2000; ++k) loop.step();  // no more samples
  const auto* f = loop.controller.telescope();
  CHECK(f->stale());
  // Extrapolated for at most max_extrapolation past the last sample, then held there.
  CHECK(std::abs(f->elevation() - last) <= 2 * kDeg * 0.15 + 1e-9);
  const std::string text(loop.controller_health.text);
  INFO(text);
  CHECK(text.find("held (TelescopeState stale") != std::string::npos);
  CHECK(loop.command_mode == msg::ACTUATOR_FORCE);  // holding, not braked
  // Without a follower the text says the elevation is fixed.
  Loop plain;
  plain.step();
  CHECK(std::string(plain.controller_health.text).find("fixed by configuration") !=
        std::string::npos);
}

TEST_CASE("services loop: 10 K colder, the estimator corrects each bar from its probe",
          "[services][telescope]") {
  const auto cooling = [](double t) {
    const double s = std::clamp((t - 0.5) / 8.0, 0.0, 1.0);
    return 293.15 - 10 * s * s * (3 - 2 * s);
  };
  const auto zenith = [](double) { return M_PI / 2; };
  LoopOptions o;
  o.thermal = invarBars();
  o.telescope = control::TelescopeFollowerParams{};
  Loop corrected(o), uncorrected(o);
  uncorrected.estimator.setThermalCorrection(false);
  for (int k = 0; k < 500; ++k) {
    corrected.step();
    uncorrected.step();
  }
  CHECK_FALSE(corrected.sim.readings().temperatures_measured());  // no telescope yet
  std::uint64_t a = 0, b = 0;
  const double err_c = run(corrected, 10.0, 0.0, zenith, cooling, a);
  const double err_u = run(uncorrected, 10.0, 0.0, zenith, cooling, b);
  INFO("pose error: corrected " << err_c * 1e9 << " nm, uncorrected " << err_u * 1e9 << " nm");
  CHECK(corrected.sim.readings().temperatures_measured());
  CHECK(corrected.estimator.correcting());
  CHECK_FALSE(uncorrected.estimator.correcting());
  // Probes within +-0.1 K of the true 283.15 K.
  for (int n = 0; n < 6; ++n)
    CHECK(std::abs(corrected.sim.readings().bar_temperature_k()[n] - 283.15) <= 0.1 + 1e-9);
  // The bars' growth over the probes' error (0.1 K x 1.2e-6 x ~1.4 m ~ 0.17 um a bar), against
  // ~17 um of bar growth uncorrected.
  CHECK(err_c < 0.5e-6);
  CHECK(err_u > 5e-6);
  // The PlatformState carries the corrected lengths (what the law closes on): they differ from
  // the raw readings by about the bars' shortening.
  const double raw = corrected.sim.readings().length_m()[0];
  const double used = corrected.last_state.sensor_lengths_m()[0];
  CHECK(std::abs(used - raw) > 5e-6);
  CHECK(uncorrected.last_state.sensor_lengths_m()[0] ==
        Approx(uncorrected.sim.readings().length_m()[0]).margin(2e-8));
}

TEST_CASE("services loop: hexapod_sim's wind wrench, faded in, off without a spectrum",
          "[services][telescope]") {
  services::SimEnvironment env;
  WindSpectrum w;
  w.force_rms = Eigen::Vector3d(15, 15, 5);
  w.torque_rms = Eigen::Vector3d(5, 5, 2);
  env.wind = w;
  const plant::PlantParams pp = Loop::plantParams(M_PI / 2);
  services::SimCycle windy(pp, 1e-3, env), calm(pp, 1e-3);
  msg::SimActuatorDrive brake;
  brake.brake(true);
  double early = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {
    windy.step(brake);
    calm.step(brake);
    const double f = windy.plant().disturbance().head<3>().norm();
    if (k < 100) early = std::max(early, f);
    if (k >= 2000) {
      sum2 += windy.plant().disturbance()(0) * windy.plant().disturbance()(0);
      ++n;
    }
    REQUIRE(calm.plant().disturbance().norm() == 0);
  }
  windy.fillOutputs(0, true);
  CHECK(windy.truth().disturbance_wrench()[0] == windy.plant().disturbance()(0));
  CHECK(early < 0.5);  // the first 0.1 s: faded in, no step
  // x force rms over 18 s of a 0.01-20 Hz spectrum: near the configured 15 N.
  CHECK(std::sqrt(sum2 / n) == Approx(15).epsilon(0.5));
}
