#include "fixtures.hpp"

#include <Eigen/SVD>
#include <catch2/catch.hpp>

#include <cmath>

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
  for (const LegSet& legs :
       {examples::actuators(), examples::generalSensors().legs, examples::similarSensors().legs}) {
    for (int k = 0; k < 20; ++k) {
      const Pose p = test::randomPose(rng, 0.2, 0.17);
      const Matrix6d J = lengthJacobian(legs, p);
      const double h = 1e-6;
      for (int i = 0; i < 6; ++i) {
        Vector6d d = Vector6d::Zero();
        d(i) = h;
        const Vector6d fd =
            (legLengths(legs, retract(p, d)) - legLengths(legs, retract(p, -d))) / (2 * h);
        CHECK((fd - J.col(i)).cwiseAbs().maxCoeff() < 1e-8);
      }
    }
  }
}

// The 1 kHz path's conditioning (no SVD): ||J||_F ||J^-1||_F from one LU. Proven bracket
// cond_2 <= bound <= 6 cond_2 (and ||J^-1||_2 <= inverse_norm <= sqrt(6) ||J^-1||_2) checked
// over the workspace (+-0.2 m, +-0.17 rad) of each example layout; on the crossed sensor
// layout the bound is observed within 3.4x of the SVD figure, and near the similar layout's
// singular set (home) the bound is as large as the SVD figure says it must be.
TEST_CASE("conditionBound brackets the SVD condition over the workspace", "[ik][condition]") {
  std::mt19937 rng(11);
  double worst_general = 0;
  for (const LegSet& legs :
       {examples::actuators(), examples::generalSensors().legs, examples::similarSensors().legs}) {
    for (int k = 0; k < 300; ++k) {
      const Pose p = test::randomPose(rng, 0.2, 0.17);
      const Matrix6d J = lengthJacobian(legs, p);
      const Eigen::JacobiSVD<Matrix6d> svd(J);
      const auto& s = svd.singularValues();
      const double c2 = s(0) / s(5);
      const ConditionBound b = conditionBound(J);
      INFO("pose " << k << " cond_2 " << c2 << " bound " << b.condition);
      CHECK(b.condition >= c2 * (1 - 1e-9));
      CHECK(b.condition <= 6 * c2 * (1 + 1e-9));
      CHECK(b.inverse_norm >= (1 / s(5)) * (1 - 1e-9));
      CHECK(b.inverse_norm <= std::sqrt(6.0) / s(5) * (1 + 1e-9));
      if (legs.base[0] == examples::generalSensors().legs.base[0])
        worst_general = std::max(worst_general, b.condition / c2);
    }
  }
  CHECK(worst_general > 1);
  CHECK(worst_general < 4);  // 3.4 seen
  // Singular and non-finite: inf, never NaN.
  CHECK(std::isinf(conditionBound(Matrix6d::Zero()).condition));
  CHECK(std::isinf(conditionBound(Matrix6d::Constant(NAN)).inverse_norm));
  const Matrix6d Js = lengthJacobian(examples::similarSensors().legs, test::exampleHome());
  CHECK(conditionBound(Js).condition >= std::min(conditionNumber(Js), 1e8));
}
