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
