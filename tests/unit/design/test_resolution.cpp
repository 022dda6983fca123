// Resolution tables and their reverse (design paper section 3.1).
#include "example_model.hpp"
#include "hexapod/design/resolution.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

TEST_CASE("motion Jacobian matches finite differences of applyMotion", "[design][resolution]") {
  const LegSet legs = test::exampleActuators();
  Pose pose = test::exampleHome();
  pose.position += Eigen::Vector3d(0.02, 0.01, -0.03);
  pose.rotation = fromFixedXYZ({0.02, 0.01, -0.04});
  const Eigen::Vector3d pivot(0.1, -0.05, 0.5);
  const Matrix6d J = design::motionJacobian(legs, pose, pivot);
  for (int i = 0; i < 6; ++i) {
    Vector6d m = Vector6d::Zero();
    m(i) = 1e-6;
    const Vector6d fd = (legLengths(legs, design::applyMotion(pose, pivot, m)) -
                         legLengths(legs, design::applyMotion(pose, pivot, -m))) /
                        2e-6;
    CHECK((fd - J.col(i)).norm() < 1e-8);
  }
}

TEST_CASE("applyMotion rotates about the pivot and then translates it", "[design][resolution]") {
  const Pose home = test::exampleHome();
  const Eigen::Vector3d pivot(0, 0, 0.5);
  Vector6d m;
  m << 0.01, 0.02, 0.03, 0.1, -0.2, 0.3;
  const Pose p = design::applyMotion(home, pivot, m);
  CHECK((p.toBase(pivot) - (home.toBase(pivot) + m.head<3>())).norm() < 1e-12);
  const FixedXYZ r = toFixedXYZ(p.rotation);
  CHECK(r.rx == Approx(0.1));
  CHECK(r.ry == Approx(-0.2));
  CHECK(r.rz == Approx(0.3));
}

TEST_CASE("resolution table: Z column equal for a symmetric hexapod, first order = Jacobian",
          "[design][resolution]") {
  const LegSet legs = test::exampleActuators();
  const Pose home = test::exampleHome();
  const Eigen::Vector3d pivot(0, 0, 0.5);
  Vector6d steps;
  steps << 1e-4, 1e-4, 1e-4, 0.1 * M_PI / 180, 0.1 * M_PI / 180, 0.1 * M_PI / 180;
  const Matrix6d T = design::resolutionTable(legs, home, pivot, steps);
  for (int n = 1; n < 6; ++n) CHECK(T(n, 2) == Approx(T(0, 2)).epsilon(1e-9));
  CHECK(T(0, 2) > 0);  // platform up: every leg longer
  // The table is exact IK; to first order it is the motion Jacobian times the steps. The
  // difference is second order (step^2 x ~1 m: ~1e-8 m for 0.1 mm, ~3e-6 m for 0.1 deg),
  // the paper's "0.0001" entries.
  const Matrix6d J = design::motionJacobian(legs, home, pivot);
  for (int i = 0; i < 3; ++i) CHECK((T.col(i) - J.col(i) * steps(i)).norm() < 1e-7);
  for (int i = 3; i < 6; ++i) CHECK((T.col(i) - J.col(i) * steps(i)).norm() < 1e-5);
  // The odd (first-order) part of a yaw about Z: legs alternate in sign, equal magnitude.
  const Matrix6d Tm = design::resolutionTable(legs, home, pivot, -steps);
  const Vector6d yaw = (T.col(5) - Tm.col(5)) / 2;
  for (int n = 1; n < 6; ++n) {
    CHECK(std::abs(yaw(n)) == Approx(std::abs(yaw(0))).epsilon(1e-9));
    CHECK(yaw(n) * yaw(n - 1) < 0);
  }
}

TEST_CASE("reverse resolution: general layout fine, paper's similar layout singular near home",
          "[design][resolution]") {
  const Pose home = test::exampleHome();
  const Eigen::Vector3d pivot(0, 0, 0.5);
  const double r = 5e-9;
  const auto general = design::platformResolution(test::exampleSensors(), home, pivot, r);
  CHECK_FALSE(general.singular);
  CHECK(general.condition < 10);
  for (int k = 0; k < 3; ++k) CHECK(general.worst_case(k) < 1e-7);
  for (int k = 0; k < 6; ++k) CHECK(general.one_sigma(k) <= general.worst_case(k));

  const auto similar_home = design::platformResolution(test::similarSensors(), home, pivot, r);
  CHECK(similar_home.singular);
  CHECK(std::isinf(similar_home.worst_case(0)));

  // Near home (3 mrad tilt + 3 mrad yaw) the similar layout is regular but orders of
  // magnitude worse than the general one at the same pose.
  Vector6d m;
  m << 0, 0, 0, 3e-3, 0, 3e-3;
  const Pose near = design::applyMotion(home, pivot, m);
  const auto s = design::platformResolution(test::similarSensors(), near, pivot, r);
  const auto g = design::platformResolution(test::exampleSensors(), near, pivot, r);
  CHECK_FALSE(s.singular);
  CHECK(s.worst_case.maxCoeff() > 100 * g.worst_case.maxCoeff());
}

TEST_CASE("resolution table reproduces the design paper's Table 1 (100-mm hexapod)",
          "[design][resolution]") {
  // The reconstruction of deploy/geometry/paper_100mm.pbtxt (and the kinematics tests).
  const double ap = 13.05, ab = 46.95;
  const double t[6] = {90 - ap, -30 + ap, -30 - ap, -150 + ap, -150 - ap, 90 + ap};
  const double b[6] = {90 - ab, -30 + ab, -30 - ab, -150 + ab, -150 - ab, 90 + ab};
  LegSet legs;
  for (int n = 0; n < 6; ++n) {
    legs.base[n] = Eigen::Vector3d(0.0906 * std::cos(b[n] * M_PI / 180),
                                   0.0906 * std::sin(b[n] * M_PI / 180), 0);
    legs.platform[n] = Eigen::Vector3d(0.0635 * std::cos(t[n] * M_PI / 180),
                                       0.0635 * std::sin(t[n] * M_PI / 180), 0);
  }
  Pose home;
  home.position = Eigen::Vector3d(0, 0, 0.08549665113186782);
  Vector6d steps;
  steps << 1e-4, 1e-4, 1e-4, 0.1 * M_PI / 180, 0.1 * M_PI / 180, 0.1 * M_PI / 180;
  const Matrix6d T = design::resolutionTable(legs, home, Eigen::Vector3d::Zero(), steps);
  // Table 1, mm. Its theta_Y column has the opposite sign convention (docs/kinematics.md).
  const double table1[6][6] = {{-0.0518, 0.0001, 0.0855, 0.0923, 0.0214, 0.0560},
                               {-0.0259, -0.0449, 0.0855, -0.0276, 0.0907, -0.0559},
                               {0.0260, 0.0449, 0.0855, -0.0647, 0.0693, 0.0560},
                               {-0.0259, 0.0449, 0.0855, -0.0647, -0.0692, -0.0559},
                               {0.0260, -0.0449, 0.0855, -0.0276, -0.0907, 0.0560},
                               {0.0519, 0.0001, 0.0855, 0.0923, -0.0214, -0.0559}};
  for (int n = 0; n < 6; ++n) {
    for (int i = 0; i < 6; ++i) {
      INFO("leg " << n + 1 << " column " << i);
      const double want = (i == 4 ? -1.0 : 1.0) * table1[n][i] * 1e-3;
      // The table is rounded to 1e-4 mm and the geometry is a reconstruction: 1.5e-4 mm.
      CHECK(T(n, i) == Approx(want).margin(1.5e-7));
    }
  }
}
