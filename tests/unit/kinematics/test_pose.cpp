#include "fixtures.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

TEST_CASE("Euler X-Z-Y and fixed-axis round trips", "[kinematics][pose]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int k = 0; k < 200; ++k) {
    const EulerXZY e{u(rng), u(rng), u(rng)};
    const EulerXZY back = toEulerXZY(fromEulerXZY(e));
    CHECK(back.phi == Approx(e.phi).margin(1e-12));
    CHECK(back.theta == Approx(e.theta).margin(1e-12));
    CHECK(back.psi == Approx(e.psi).margin(1e-12));
    const FixedXYZ f{u(rng), u(rng), u(rng)};
    const FixedXYZ fb = toFixedXYZ(fromFixedXYZ(f));
    CHECK(fb.rx == Approx(f.rx).margin(1e-12));
    CHECK(fb.ry == Approx(f.ry).margin(1e-12));
    CHECK(fb.rz == Approx(f.rz).margin(1e-12));
  }
}

TEST_CASE("Euler X-Z-Y matrix is the paper's eq. 15", "[kinematics][pose]") {
  const double phi = 0.3, theta = -0.2, psi = 0.5;
  const Eigen::Matrix3d R = fromEulerXZY({phi, theta, psi}).toRotationMatrix();
  using std::cos;
  using std::sin;
  CHECK(R(0, 0) == Approx(cos(psi) * cos(theta)));
  CHECK(R(0, 1) == Approx(-cos(psi) * sin(theta) * cos(phi) + sin(psi) * sin(phi)));
  CHECK(R(1, 0) == Approx(sin(theta)));
  CHECK(R(1, 2) == Approx(-cos(theta) * sin(phi)));
  CHECK(R(2, 0) == Approx(-sin(psi) * cos(theta)));
  CHECK(R(2, 2) == Approx(-sin(psi) * sin(theta) * sin(phi) + cos(psi) * cos(phi)));
}

TEST_CASE("fixed-axis convention is R = Rz Ry Rx", "[kinematics][pose]") {
  const Eigen::Matrix3d R = fromFixedXYZ({0.1, 0.2, 0.3}).toRotationMatrix();
  const Eigen::Matrix3d E = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  CHECK((R - E).norm() < 1e-15);
}

TEST_CASE("retract and difference are inverse; pivot stays put", "[kinematics][pose]") {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Pose a = test::randomPose(rng, 0.2, 0.3);
    const Pose b = test::randomPose(rng, 0.2, 0.3);
    const Pose c = retract(b, difference(a, b));
    CHECK(test::positionError(a, c) < 1e-14);
    CHECK(test::rotationError(a, c) < 1e-14);
    const Eigen::Vector3d pivot(0.1, -0.2, 0.5);
    const Pose r = rotateAboutPivot(a, fromFixedXYZ({0.01, -0.02, 0.03}), pivot);
    CHECK((r.toBase(pivot) - a.toBase(pivot)).norm() < 1e-14);
  }
  CHECK(Pose{Eigen::Vector3d::Zero(), Eigen::Quaterniond(-1, 0, 0, 0)}.canonical().rotation.w() ==
        1.0);
}
