#include "fixtures.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

TEST_CASE("example geometry leg lengths at home", "[kinematics][ik]") {
  const Pose home = test::exampleHome();
  const Vector6d la = legLengths(examples::actuators(), home);
  const Vector6d ls = legLengths(examples::generalSensors().legs, home);
  // base 1.2 m at -15 deg, platform 0.9 m at -45 deg, height 1 m
  const double d2 = 1.2 * 1.2 + 0.9 * 0.9 - 2 * 1.2 * 0.9 * std::cos(30.0 * M_PI / 180.0);
  for (int n = 0; n < 6; ++n) {
    CHECK(la(n) == Approx(std::sqrt(d2 + 1.0)).epsilon(1e-14));
    // sensors: 60 deg apart in azimuth, radii 1.1/0.8 m (even) or 1.0/0.7 m (odd), height 1 m
    const double rb = n % 2 == 0 ? 1.1 : 1.0, rp = n % 2 == 0 ? 0.8 : 0.7;
    CHECK(ls(n) == Approx(std::sqrt(rb * rb + rp * rp - rb * rp + 1.0)).epsilon(1e-14));
  }
  CHECK(conditionNumber(lengthJacobian(examples::actuators(), home)) == Approx(2.4).epsilon(0.1));
}

TEST_CASE("length Jacobian matches central finite differences", "[kinematics][ik][jacobian]") {
  std::mt19937 rng(3);
  for (const LegSet& legs : {examples::actuators(), examples::generalSensors().legs,
                             examples::similarSensors().legs}) {
    for (int k = 0; k < 20; ++k) {
      const Pose p = test::randomPose(rng, 0.2, 0.17);
      const Matrix6d J = lengthJacobian(legs, p);
      const double h = 1e-6;
      for (int i = 0; i < 6; ++i) {
        Vector6d d = Vector6d::Zero();
        d(i) = h;
        const Vector6d fd = (legLengths(legs, retract(p, d)) - legLengths(legs, retract(p, -d))) / (2 * h);
        CHECK((fd - J.col(i)).cwiseAbs().maxCoeff() < 1e-8);
      }
    }
  }
}
