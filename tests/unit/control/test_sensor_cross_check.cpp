// The sensor cross-check (control::SensorCrossCheck) in a lockstep loop with the plant and the
// deployed law: each sensor fault is caught within its budget and names its channel; nominal
// moves at the planner's limits and slow tracking, at zenith and horizon with the deployed
// sensor grade, trip nothing; actuator faults are explained by the compliance correction.
#include "cross_check_loop.hpp"
#include "hexapod/control/sensor_cross_check.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <stdexcept>

using namespace hexapod;
using namespace hexapod::control;
using hexapod::test::CrossCheckLoop;

namespace {

// Armed after settle (20) + learning (100) samples; faults come later, in a move.
constexpr int kArmedBy = 200;

Pose offset(double x, double y, double z, double rx, double ry, double rz) {
  return retract(plant::example::home(), (Vector6d() << x, y, z, rx, ry, rz).finished());
}

struct Detection {
  int cycles = -1;  ///< from the injection to the trip, -1: none
  int channel = 0;
};

// Moves, injects at `at` cycles on `channel`, runs `budget` + 20 cycles more.
Detection detect(plant::SensorFault f, double value, int channel, int budget, double elevation) {
  test::LoopOptions o;
  o.elevation = elevation;
  CrossCheckLoop loop(o);
  loop.run(kArmedBy);
  REQUIRE(loop.check().result().state == CrossCheckState::Armed);
  REQUIRE_FALSE(loop.check().result().tripped);
  loop.moveTo(offset(0.01, -0.005, 0.004, 0.002, -0.001, 0.001));
  loop.run(400);  // at speed
  REQUIRE(loop.moving());
  REQUIRE(loop.firstTrip() < 0);
  const int at = loop.cycle();
  loop.plant().injectSensorFault(channel, f, value);
  loop.run(budget + 20);
  Detection d;
  if (loop.firstTrip() >= 0) d = {loop.firstTrip() - at, loop.tripChannel()};
  return d;
}

}  // namespace

TEST_CASE("Cross-check: each sensor fault is caught within its budget and names its channel",
          "[control][cross-check]") {
  struct Case {
    const char* name;
    plant::SensorFault fault;
    double value;
    int budget;  // cycles (1 ms)
  };
  const Case cases[] = {
      {"stuck", plant::SensorFault::Stuck, 0, 5},
      {"jump 5 um", plant::SensorFault::Jump, 5e-6, 5},
      {"jump -5 um", plant::SensorFault::Jump, -5e-6, 5},
      {"jump 500 um", plant::SensorFault::Jump, 5e-4, 5},
      {"noise 1 um rms", plant::SensorFault::Noise, 1e-6, 100},
      {"drift 10 um/s", plant::SensorFault::Drift, 1e-5, 100},
      {"drift -10 um/s", plant::SensorFault::Drift, -1e-5, 100},
  };
  for (const Case& c : cases) {
    for (int channel : {0, 2, 5}) {
      for (double elevation : {M_PI / 2, 0.0}) {
        const Detection d = detect(c.fault, c.value, channel, c.budget, elevation);
        INFO(c.name << " on sensor " << channel + 1 << " elevation " << elevation);
        std::printf("cross-check: %-14s sensor %d elevation %.2f: %d cycles\n", c.name, channel + 1,
                    elevation, d.cycles);
        REQUIRE(d.cycles >= 0);
        CHECK(d.cycles <= c.budget);
        CHECK(d.channel == channel + 1);
      }
    }
  }
}

TEST_CASE(
    "Cross-check: no trip over moves at the planner's limits and tracking, zenith and "
    "horizon, deployed sensor grade",
    "[control][cross-check]") {
  long samples = 0;
  std::uint64_t transients = 0;
  std::array<double, 3> worst{};
  for (double elevation : {M_PI / 2, 0.0}) {
    for (std::uint64_t seed : {1u, 2u}) {
      test::LoopOptions o;
      o.elevation = elevation;
      o.seed = seed;
      CrossCheckLoop loop(o);
      loop.run(kArmedBy);
      // Long moves at the hard velocity / acceleration / jerk limits, reversing every axis,
      // with a hold between them, then slow tracking (a sidereal-like ramp, 20 um/s and 10
      // urad/s: the same move at tracking limits).
      const Pose goals[] = {offset(0.1, -0.08, 0.05, 0.02, -0.03, 0.05),
                            offset(-0.1, 0.1, -0.05, -0.03, 0.02, -0.05), offset(0, 0, 0, 0, 0, 0)};
      for (const Pose& g : goals) {
        loop.moveTo(g);
        while (loop.moving()) loop.step();
        loop.run(300);
      }
      trajectory::MoveLimits track;
      track.translation = {2e-5, 1e-4, 1e-3};
      track.rotation = {1e-5, 1e-4, 1e-3};
      loop.moveTo(offset(2e-4, -1e-4, 5e-5, 1e-4, -5e-5, 1e-4), track);
      loop.run(4000);
      INFO("elevation " << elevation << " seed " << seed << ": " << loop.armedSamples()
                        << " samples");
      CHECK(loop.firstTrip() < 0);
      CHECK(loop.firstBrake() < 0);
      samples += loop.armedSamples();
      transients += loop.check().result().transients;
      for (std::size_t t = 0; t < 3; ++t) worst[t] = std::max(worst[t], loop.worstRatio()[t]);
    }
  }
  std::printf(
      "cross-check nominal: %ld armed samples, no trip; worst figure / threshold: instant %.3f, "
      "rms %.3f, bias %.3f; %llu samples with a force-step allowance\n",
      samples, worst[0], worst[1], worst[2], static_cast<unsigned long long>(transients));
}

TEST_CASE("Cross-check: the derived thresholds at home fit the faults' budgets",
          "[control][cross-check]") {
  for (double elevation : {M_PI / 2, 0.0}) {
    test::LoopOptions o;
    o.elevation = elevation;
    CrossCheckLoop loop(o);
    loop.run(kArmedBy + 100);
    const CrossCheckResult& r = loop.check().result();
    REQUIRE(r.state == CrossCheckState::Armed);
    std::printf(
        "cross-check thresholds at home, elevation %.2f (um): instant %.3f..%.3f, rms "
        "%.3f..%.3f, bias %.3f..%.3f; baseline %.3f..%.3f\n",
        elevation, 1e6 * r.instant.minCoeff(), 1e6 * r.instant.maxCoeff(),
        1e6 * r.rms_threshold.minCoeff(), 1e6 * r.rms_threshold.maxCoeff(),
        1e6 * r.bias_threshold.minCoeff(), 1e6 * r.bias_threshold.maxCoeff(),
        1e6 * r.baseline.minCoeff(), 1e6 * r.baseline.maxCoeff());
    // A 5 um jump must clear the instantaneous threshold with room for the noise, 100 ms of a
    // 10 um/s drift (1 um) the slow-bias one, and 1 um rms the rms one.
    CHECK(r.instant.maxCoeff() < 4e-6);
    CHECK(r.bias_threshold.maxCoeff() < 0.9e-6);
    CHECK(r.rms_threshold.maxCoeff() < 0.7e-6);
    // The +-3 um grade's systematic errors are what the baseline learned.
    CHECK(r.baseline.cwiseAbs().maxCoeff() < 3.5e-6);
    CHECK(r.baseline.cwiseAbs().maxCoeff() > 0.3e-6);
  }
}

TEST_CASE("Cross-check: actuator faults are explained by the compliance correction",
          "[control][cross-check]") {
  // The feedback reports the force the drive delivers (the simulator's drive force after the
  // fault, like an amplifier's current): the spring force follows from it, so the actuator
  // lengths stay predicted and no sensor is blamed. Detecting the actuator fault itself is
  // actuator health's (commanded vs applied force), not this check's.
  struct Case {
    const char* name;
    plant::ActuatorFault fault;
    double value;
  };
  const Case cases[] = {{"dead", plant::ActuatorFault::Dead, 0},
                        {"partial 50 %", plant::ActuatorFault::Partial, 0.5},
                        {"saturated 20 kN", plant::ActuatorFault::Saturated, 2e4}};
  for (const Case& c : cases) {
    for (int channel : {1, 4}) {
      CrossCheckLoop loop;
      loop.run(kArmedBy);
      loop.moveTo(offset(0.01, -0.005, 0.004, 0.002, -0.001, 0.001));
      loop.run(400);
      loop.plant().injectActuatorFault(channel, c.fault, c.value);
      loop.run(500);
      INFO(c.name << " on actuator " << channel + 1 << ": worst instant ratio "
                  << loop.worstRatio()[0] << ", trip at " << loop.firstTrip() << " on sensor "
                  << loop.tripChannel() << ", law state " << static_cast<int>(loop.law().state()));
      std::printf(
          "cross-check: actuator %-16s on %d: law brakes after %d cycles; held %llu samples; "
          "worst figure / threshold %.3f %.3f %.3f\n",
          c.name, channel + 1, loop.firstBrake() < 0 ? -1 : loop.firstBrake() - 600,
          static_cast<unsigned long long>(loop.check().result().transients), loop.worstRatio()[0],
          loop.worstRatio()[1], loop.worstRatio()[2]);
      CHECK(loop.firstTrip() < 0);
    }
  }
}

TEST_CASE(
    "Cross-check: a stuck channel in a slow move is caught once its error reaches the "
    "instantaneous threshold",
    "[control][cross-check]") {
  // A stuck channel agrees while its length stands still; in a move its error grows at the
  // channel's rate v, so no derived threshold T_i can see it before T_i / v (docs/faults.md):
  // at the bench's 0.5 mm/s along x sensor 3 moves 0.15 mm/s, T_i / v = 9 ms. Caught then,
  // plus the feedback's sample and the two samples over the threshold.
  for (int channel : {2, 5}) {
    CrossCheckLoop loop;
    loop.run(kArmedBy);
    trajectory::MoveLimits slow = test::plannerLimits();
    slow.translation.velocity = 0.5e-3;
    loop.moveTo(offset(1e-3, 0, 0, 0, 0, 0), slow);
    loop.run(600);  // at speed (0.5 mm/s after 10 ms)
    REQUIRE(loop.moving());
    const CrossCheckResult& r = loop.check().result();
    REQUIRE(r.state == CrossCheckState::Armed);
    const double rate =
        std::abs((lengthJacobian(plant::example::sensors(), loop.plant().truePose()) *
                  (Vector6d() << 0.5e-3, 0, 0, 0, 0, 0).finished())(channel));
    const int reach = static_cast<int>(std::ceil(r.instant(channel) / (rate * 1e-3)));
    const int at = loop.cycle();
    loop.plant().injectSensorFault(channel, plant::SensorFault::Stuck);
    loop.run(reach + 20);
    INFO("sensor " << channel + 1 << " at " << rate * 1e3 << " mm/s: T_i "
                   << r.instant(channel) * 1e6 << " um reached after " << reach << " cycles");
    REQUIRE(loop.firstTrip() >= 0);
    const int cycles = loop.firstTrip() - at;
    std::printf(
        "cross-check: stuck in a 0.5 mm/s move, sensor %d (%.3f mm/s): %d cycles, T_i / v "
        "%d\n",
        channel + 1, rate * 1e3, cycles, reach);
    CHECK(cycles <= reach + 4);
    CHECK(loop.tripChannel() == channel + 1);
  }
}

TEST_CASE(
    "Cross-check: a channel braked for a jump agrees again once cleared, whatever the move was "
    "doing at the brake",
    "[control][cross-check]") {
  // Under the brake the payload settles on the springs to its static load. A brake while a move
  // accelerates used to take the last forces before it (with the payload's inertia in them) for
  // that load: ~1 um left in sensor space for good, the cleared channel never agreed again
  // (docs/faults.md, "Found on 2026-12-24"). Each case: a 5 um jump in a move, braked, the
  // channel cleared 0.2 s later; it must agree again within 4 s, and the residual settle well
  // inside the thresholds.
  struct Case {
    const char* what;
    Vector6d move;  // [x y z rx ry rz] from home, m and rad
    int at;         // cycles into the move
    int channel;    // 0-5
  };
  const auto v = [](double x, double y, double z, double rx, double ry, double rz) {
    return (Vector6d() << x, y, z, rx, ry, rz).finished();
  };
  const Case cases[] = {
      {"5 mm x, accelerating", v(5e-3, 0, 0, 0, 0, 0), 100, 2},
      {"5 mm x, at the peak of speed", v(5e-3, 0, 0, 0, 0, 0), 300, 2},
      {"5 mm x, decelerating", v(5e-3, 0, 0, 0, 0, 0), 600, 0},
      {"20 mm x, at constant speed", v(20e-3, 0, 0, 0, 0, 0), 800, 4},
      {"20 mm z, accelerating", v(0, 0, 20e-3, 0, 0, 0), 300, 2},
      {"3 mrad about x", v(0, 0, 0, 3e-3, 0, 0), 300, 5},
      {"3 mrad about y", v(0, 0, 0, 0, 3e-3, 0), 500, 1},
      {"a move in all six axes", v(10e-3, -5e-3, 4e-3, 2e-3, -1e-3, 1e-3), 300, 3},
  };
  for (const Case& c : cases) {
    CrossCheckLoop loop;
    loop.run(kArmedBy);
    loop.moveTo(retract(plant::example::home(), c.move));
    loop.run(c.at);
    REQUIRE(loop.moving());
    loop.plant().injectSensorFault(c.channel, plant::SensorFault::Jump, 5e-6);
    loop.run(200);
    INFO(c.what << ", sensor " << c.channel + 1);
    REQUIRE(loop.firstBrake() >= 0);
    REQUIRE(loop.tripChannel() == c.channel + 1);
    REQUIRE(loop.check().result().tripped);
    loop.plant().clearFaults(c.channel);
    int agreed = -1;
    double tail = 0;
    for (int i = 0; i < 5000; ++i) {
      loop.step();
      const CrossCheckResult& r = loop.check().result();
      if (agreed < 0 && !r.tripped) agreed = i;
      if (i >= 4000) tail = std::max(tail, r.residual.cwiseAbs().maxCoeff());
    }
    std::printf(
        "cross-check: %s, sensor %d: agrees again %d ms after the clear, residual %.3f um\n",
        c.what, c.channel + 1, agreed, tail * 1e6);
    CHECK(agreed >= 0);
    CHECK(agreed <= 4000);
    CHECK(tail < 0.2e-6);
    CHECK(loop.check().result().state == CrossCheckState::Armed);
  }
}

TEST_CASE(
    "Cross-check: steel actuators and structure cooling 10 K in an hour trip nothing (the check "
    "does not model their growth; its baseline follows)",
    "[control][cross-check]") {
  // The motor encoders do not see an actuator's thermal growth (alpha L0 dT: 156 um for steel,
  // 1.3 m and 10 K), so the check's prediction drifts with it; the baseline follows slow
  // changes while every channel is well inside its thresholds (baseline_time 10 s). A night's
  // 10 K over 8 h is far inside; 10 K in an hour (deploy/telescope/night_cooling.csv) still
  // is; 10 K in 10 minutes trips the bias test within 5 s (docs/faults.md).
  test::LoopOptions o;
  o.thermal.actuator_expansion = 1.2e-5;
  o.thermal.structure_expansion = 1.2e-5;
  CrossCheckLoop loop(o);
  loop.run(kArmedBy);
  REQUIRE(loop.check().result().state == CrossCheckState::Armed);
  const double rate = -10.0 / 3600;  // K/s
  for (int i = 0; i < 60000; ++i) {
    loop.plant().setTemperatures(Temperatures::uniform(293.15 + rate * i * 1e-3));
    loop.step();
  }
  std::printf("cross-check: steel cooling 10 K/h over 60 s: worst ratio %.2f instant, %.2f bias\n",
              loop.worstRatio()[0], loop.worstRatio()[2]);
  CHECK(loop.firstTrip() < 0);
  CHECK(loop.worstRatio()[2] < 0.7);
  CHECK(loop.check().result().state == CrossCheckState::Armed);
}
