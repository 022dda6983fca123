// Joint angles over a move (design paper eqs. 2-3, with the division the paper lacks).
#include "example_model.hpp"
#include "hexapod/design/joint_angles.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

TEST_CASE("law of cosines on known triangles", "[design][joint_angles]") {
  CHECK(design::lawOfCosinesAngle(1, 1, std::sqrt(2.0)) == Approx(M_PI / 2));
  CHECK(design::lawOfCosinesAngle(1, 1, 1) == Approx(M_PI / 3));
  CHECK(design::lawOfCosinesAngle(2, 2, 0) == 0);
  CHECK(design::lawOfCosinesAngle(1, 2, 3) == Approx(M_PI));  // degenerate, clamped
  // Lengths that are not unit: the paper's eq. 2 without the division would be wrong here.
  CHECK(design::lawOfCosinesAngle(3, 4, 5) == Approx(M_PI / 2));
}

TEST_CASE("joint angle by the law of cosines equals the direct vector angle",
          "[design][joint_angles]") {
  const design::DesignModel model = test::exampleModel();
  const Pose from = model.home;
  Vector6d m;
  m << 0.08, -0.05, 0.04, 0.05, -0.03, 0.07;
  const Pose to = design::applyMotion(from, model.pivot, m);
  const design::JointAngles a = design::jointAngles(model.actuators, from, to);
  const LegSet& legs = model.actuators.legs;
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d l0 = from.toBase(legs.platform[n]) - legs.base[n];
    const Eigen::Vector3d lf = to.toBase(legs.platform[n]) - legs.base[n];
    CHECK(a.base_swing(n) == Approx(design::vectorAngle(l0, lf)).margin(1e-7));
    // Platform side: leg directions seen in the platform frame.
    const Eigen::Vector3d p0 = from.R().transpose() * l0;
    const Eigen::Vector3d pf = to.R().transpose() * lf;
    CHECK(a.platform_swing(n) == Approx(design::vectorAngle(p0, pf)).margin(1e-7));
    // Mounting axes are the home leg directions: the angle from the axis is the swing.
    CHECK(a.base_from_axis(n) == Approx(a.base_swing(n)).margin(1e-7));
    CHECK(a.platform_from_axis(n) == Approx(a.platform_swing(n)).margin(1e-7));
    CHECK(a.base_swing(n) > 1e-3);
  }
}

TEST_CASE("joint angles relative to tilted mounting axes", "[design][joint_angles]") {
  design::DesignModel model = test::exampleModel();
  // Base joints mounted vertically: at home the angle is the leg's inclination from vertical.
  for (int n = 0; n < 6; ++n) model.actuators.base_axes[n] = Eigen::Vector3d::UnitZ();
  const design::JointAngles a = design::jointAngles(model.actuators, model.home, model.home);
  for (int n = 0; n < 6; ++n) {
    CHECK(a.base_swing(n) == 0);
    CHECK(a.base_from_axis(n) == Approx(std::acos(1.0 / 1.1744722763120516)));
    CHECK(a.platform_from_axis(n) == Approx(0).margin(1e-12));
  }
}
