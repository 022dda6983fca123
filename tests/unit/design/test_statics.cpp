// Statics and stiffness (design paper section 3.3; common/kinematics/src/statics.cpp).
#include "example_model.hpp"
#include "hexapod/design/loads.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

using namespace hexapod;

namespace {

Pose offsetPose() {
  Pose p = test::exampleHome();
  p.position += Eigen::Vector3d(0.05, -0.03, 0.02);
  p.rotation = fromFixedXYZ({0.03, -0.02, 0.05});
  return p;
}

// Wrench of gravity on the payload, about the platform origin.
Vector6d gravityWrench(const Pose& pose, const Payload& payload, const Eigen::Vector3d& g) {
  Vector6d w;
  w.head<3>() = payload.mass * g;
  w.tail<3>() = (pose.R() * payload.com_platform).cross(payload.mass * g);
  return w;
}

}  // namespace

TEST_CASE("gravity at elevation follows the convention", "[design][statics]") {
  CHECK(gravityAtElevation(M_PI / 2).isApprox(Eigen::Vector3d(0, 0, -9.80665)));
  CHECK((gravityAtElevation(0) - Eigen::Vector3d(0, -9.80665, 0)).norm() < 1e-12);
  CHECK(gravityAtElevation(0.3, 2.0).norm() == Approx(2.0));
}

TEST_CASE("leg forces balance gravity: J^T f = -gravity wrench", "[design][statics]") {
  const LegSet legs = test::exampleActuators();
  const Payload payload = test::examplePayload();
  for (const Pose& pose : {test::exampleHome(), offsetPose()}) {
    for (double elevation : {M_PI / 2, 1.0, 0.3, 0.0}) {
      const Eigen::Vector3d g = gravityAtElevation(elevation);
      const Vector6d f = legForcesHoldingPayload(legs, pose, payload, g);
      const Vector6d residual =
          lengthJacobian(legs, pose).transpose() * f + gravityWrench(pose, payload, g);
      CHECK(residual.norm() < 1e-9 * payload.mass * 9.80665);
      // Independently: sum of forces along the legs and their moments about the base origin.
      Eigen::Vector3d F = payload.mass * g;
      Eigen::Vector3d M = pose.toBase(payload.com_platform).cross(payload.mass * g);
      const auto u = legDirections(legs, pose);
      for (int n = 0; n < 6; ++n) {
        F += f(n) * u.col(n);
        M += pose.toBase(legs.platform[n]).cross(f(n) * u.col(n));
      }
      CHECK(F.norm() < 1e-7);
      CHECK(M.norm() < 1e-7);
    }
  }
}

TEST_CASE("at the zenith a centred payload loads the symmetric legs equally, in compression",
          "[design][statics]") {
  const LegSet legs = test::exampleActuators();
  const Vector6d f = design::legLoads(legs, test::exampleHome(), test::examplePayload(), M_PI / 2);
  const double uz = 1.0 / 1.1744722763120516;  // vertical component of each unit leg
  for (int n = 0; n < 6; ++n) {
    CHECK(f(n) > 0);
    CHECK(f(n) == Approx(5000 * 9.80665 / (6 * uz)).epsilon(1e-9));
  }
}

TEST_CASE("singular legs throw KinematicsError", "[design][statics]") {
  LegSet legs = test::exampleActuators();
  for (int n = 0; n < 6; ++n) legs.platform[n] = legs.base[n];  // all legs vertical, parallel
  CHECK_THROWS_AS(legForcesHoldingPayload(legs, test::exampleHome(), test::examplePayload(),
                                          gravityAtElevation(1.0)),
                  KinematicsError);
}

TEST_CASE("series stiffness (paper eq. 4)", "[design][statics]") {
  CHECK(seriesStiffness({2e8}) == Approx(2e8));
  CHECK(seriesStiffness({1e8, 1e8}) == Approx(5e7));
  CHECK(seriesStiffness({3e8, 6e8, 6e8}) == Approx(1.5e8));
  CHECK_THROWS(seriesStiffness({1e8, 0.0}));
  CHECK_THROWS(seriesStiffness({}));
}

TEST_CASE("Cartesian stiffness is symmetric positive definite and matches finite differences",
          "[design][statics]") {
  const LegSet legs = test::exampleActuators();
  Vector6d k;
  k << 2e8, 2e8, 1.5e8, 2e8, 2.5e8, 2e8;
  for (const Pose& pose : {test::exampleHome(), offsetPose()}) {
    const Matrix6d K = cartesianStiffness(legs, pose, k);
    CHECK((K - K.transpose()).norm() < 1e-12 * K.norm());
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(K);
    CHECK(eig.eigenvalues().minCoeff() > 0);
    // Legs as springs with rest lengths at `pose`: the restoring wrench of a small
    // displacement is -K delta to first order (no preload, so no geometric term).
    const Vector6d l0 = legLengths(legs, pose);
    auto wrench = [&](const Vector6d& delta) {
      const Pose p = retract(pose, delta);
      const Vector6d f = -(k.array() * (legLengths(legs, p) - l0).array()).matrix();
      return Vector6d(lengthJacobian(legs, p).transpose() * f);
    };
    Matrix6d Kfd;
    for (int i = 0; i < 6; ++i) {
      Vector6d d = Vector6d::Zero();
      d(i) = 1e-6;
      Kfd.col(i) = -(wrench(d) - wrench(-d)) / 2e-6;
    }
    CHECK((Kfd - K).norm() < 1e-6 * K.norm());
  }
}

TEST_CASE("stiffness about the pivot is the same springs in pivot coordinates",
          "[design][statics]") {
  const LegSet legs = test::exampleActuators();
  const Vector6d k = Vector6d::Constant(2e8);
  const Pose home = test::exampleHome();
  const Eigen::Vector3d pivot(0, 0, 0.5);
  const Matrix6d Kp = design::stiffnessAboutPivot(legs, home, pivot, k);
  // Energy of a pivot motion equals the energy of the equivalent retract displacement.
  Vector6d m;
  m << 1e-6, -2e-6, 3e-6, 1e-6, 2e-6, -1e-6;
  const Matrix6d Jm = design::motionJacobian(legs, home, pivot);
  const Vector6d dl = Jm * m;
  CHECK(m.dot(Kp * m) == Approx((k.array() * dl.array().square()).sum()).epsilon(1e-9));
  // Translations are the same in both coordinates.
  const Matrix6d K = cartesianStiffness(legs, home, k);
  CHECK((Kp.topLeftCorner<3, 3>() - K.topLeftCorner<3, 3>()).norm() < 1e-9 * K.norm());
  const Vector6d ax = design::axisStiffness(K);
  for (int i = 0; i < 6; ++i) CHECK(ax(i) <= K(i, i) * (1 + 1e-12));
}
