// plant::brakeBound / faultForceChange: the model's bound of the excursion before the brakes
// bite (docs/actuator_faults.md), against its own formula and against the plant it models.
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/brake_bound.hpp"
#include "hexapod/plant/example.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace hexapod;
using namespace hexapod::plant;

namespace {

PlantParams exampleParams() { return example::params(); }

}  // namespace

TEST_CASE("faultForceChange: dead, partial, saturated (clamped); bad input named",
          "[plant][brake_bound]") {
  CHECK(faultForceChange(ActuatorFault::Dead, 0, 9600, 5e4) == Approx(-9600));
  CHECK(faultForceChange(ActuatorFault::Partial, 0.5, 9600, 5e4) == Approx(-4800));
  CHECK(faultForceChange(ActuatorFault::Saturated, 2e4, 9600, 5e4) == Approx(10400));
  CHECK(faultForceChange(ActuatorFault::Saturated, 1e9, 9600, 5e4) == Approx(40400));
  CHECK(faultForceChange(ActuatorFault::Saturated, -1e9, 9600, 5e4) == Approx(-59600));
  CHECK_THROWS_AS(faultForceChange(ActuatorFault::None, 0, 9600, 5e4), std::invalid_argument);
  CHECK_THROWS_AS(faultForceChange(ActuatorFault::Partial, 1.5, 9600, 5e4), std::invalid_argument);
  CHECK_THROWS_AS(faultForceChange(ActuatorFault::Dead, 0, NAN, 5e4), std::invalid_argument);
}

TEST_CASE("brakeBound: the formula's terms", "[plant][brake_bound]") {
  const PlantParams p = exampleParams();
  const Pose home = example::home();
  const Vector6d still = Vector6d::Zero();
  const double k = p.actuator.stiffness, w = std::sqrt(k / p.actuator.reflected_mass);
  // No fault time: nothing moves.
  CHECK(brakeBound(p.actuator, p.actuators, home, 1, 9600, still, 0).translation_m == 0);
  // One cycle: w t = 2 rad (k 2e8 N/m, 50 kg).
  const BrakeBound one = brakeBound(p.actuator, p.actuators, home, 1, -9600, still, 1e-3);
  CHECK(one.motor_m == Approx(9600 / k * (1 - std::cos(w * 1e-3))));
  const Vector6d col = lengthJacobian(p.actuators, home).inverse().col(1);
  CHECK(one.translation_m == Approx(2 * col.head<3>().norm() * one.motor_m));
  CHECK(one.rotation_rad == Approx(2 * col.tail<3>().norm() * one.motor_m));
  // Linear in |dF|; beyond w t = pi the full 2 |dF| / k.
  CHECK(brakeBound(p.actuator, p.actuators, home, 1, 4800, still, 1e-3).translation_m ==
        Approx(one.translation_m / 2));
  CHECK(brakeBound(p.actuator, p.actuators, home, 1, 9600, still, 20e-3).motor_m ==
        Approx(2 * 9600 / k));
  // The motion during the fault time adds |v| t.
  const Vector6d twist = (Vector6d() << 3e-4, 4e-4, 0, 0, 1e-4, 0).finished();
  const BrakeBound moving = brakeBound(p.actuator, p.actuators, home, 1, 9600, twist, 1e-3);
  CHECK(moving.translation_m == Approx(one.translation_m + 5e-4 * 1e-3));
  CHECK(moving.rotation_rad == Approx(one.rotation_rad + 1e-4 * 1e-3));
  CHECK_THROWS_AS(brakeBound(p.actuator, p.actuators, home, 6, 9600, still, 1e-3),
                  std::invalid_argument);
  CHECK_THROWS_AS(brakeBound(p.actuator, p.actuators, home, 1, 9600, still, -1),
                  std::invalid_argument);
}

TEST_CASE("brakeBound holds for the plant: a drive fails at rest, the brake bites a cycle later",
          "[plant][brake_bound]") {
  struct Case {
    ActuatorFault kind;
    double value;
  };
  for (const Case c : {Case{ActuatorFault::Dead, 0}, Case{ActuatorFault::Partial, 0.5},
                       Case{ActuatorFault::Saturated, 2e4}}) {
    DYNAMIC_SECTION("fault " << static_cast<int>(c.kind)) {
      Plant sim(exampleParams());  // zenith, at rest at home, legs loaded statically
      const Pose at_fault = sim.truePose();
      const Vector6d hold = sim.holdingForces(at_fault);
      const double dF = faultForceChange(c.kind, c.value, sim.driveForces()(1),
                                         sim.params().actuator.force_limit);
      sim.injectActuatorFault(1, c.kind, c.value);
      sim.step(hold, 1e-3);  // the faulty cycle
      sim.setBrake(true);
      double um = 0, urad = 0;
      for (int i = 0; i < 1000; ++i) {
        sim.step(hold, 1e-3);
        const Vector6d e = difference(sim.truePose(), at_fault);
        um = std::max(um, 1e6 * e.head<3>().norm());
        urad = std::max(urad, 1e6 * e.tail<3>().norm());
      }
      const BrakeBound b = brakeBound(sim.params().actuator, sim.params().actuators, at_fault, 1,
                                      dF, Vector6d::Zero(), 1e-3);
      INFO("excursion " << um << " um " << urad << " urad; bound " << 1e6 * b.translation_m
                        << " um " << 1e6 * b.rotation_rad << " urad");
      CHECK(um <= 1e6 * b.translation_m);
      CHECK(urad <= 1e6 * b.rotation_rad);
      // A bound, not a guess an order off: the plant reaches more than a third of it.
      CHECK(um >= 1e6 * b.translation_m / 3);
    }
  }
}
