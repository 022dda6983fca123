// User frame: toBase / fromBase are inverse, the pivot stays put under a pure rotation, the
// offset of CMD_MOVE_RELATIVE composes rotations about fixed axes, and a pivot change moves
// the frame's origin but not the rotation angles.
#include "hexapod/trajectory/user_frame.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod;
using namespace hexapod::trajectory;

namespace {

constexpr double kDeg = M_PI / 180;

Pose exampleHome() {
  Pose home;
  home.position = Eigen::Vector3d(0.001, -0.002, 1.0);
  home.rotation = fromFixedXYZ({0.002, -0.001, 0.003});
  return home;
}

UserPose user(double x, double y, double z, double rx, double ry, double rz) {
  UserPose u;
  u.translation = Eigen::Vector3d(x, y, z);
  u.rotation = Eigen::Vector3d(rx, ry, rz);
  return u;
}

double poseError(const Pose& a, const Pose& b) {
  return (a.position - b.position).norm() + rotationDistance(a, b);
}

}  // namespace

TEST_CASE("User frame: fromBase inverts toBase and toBase inverts fromBase",
          "[trajectory][user_frame]") {
  const UserFrame f(exampleHome(), Eigen::Vector3d(0.05, -0.02, 0.5));
  const UserPose cases[] = {
      user(0, 0, 0, 0, 0, 0),
      user(0.05, -0.03, 0.02, 0.5 * kDeg, -0.3 * kDeg, 0.2 * kDeg),
      user(-0.2, 0.2, -0.2, 10 * kDeg, -10 * kDeg, 10 * kDeg),
      user(0, 0, 0.1, 170 * kDeg, 80 * kDeg, -175 * kDeg),
  };
  for (const UserPose& u : cases) {
    const UserPose back = f.fromBase(f.toBase(u));
    CHECK((back.translation - u.translation).norm() < 1e-13);
    CHECK((back.rotation - u.rotation).norm() < 1e-12);
    const Pose p = f.toBase(u);
    CHECK(poseError(f.toBase(f.fromBase(p)), p) < 1e-13);
  }
  // Home is the origin of the user frame.
  const UserPose h = f.fromBase(exampleHome());
  CHECK(h.translation.norm() < 1e-15);
  CHECK(h.rotation.norm() < 1e-15);
  CHECK(poseError(f.toBase(UserPose{}), exampleHome()) < 1e-15);
}

TEST_CASE("User frame: a pure rotation leaves the pivot where it is, rotated about base axes",
          "[trajectory][user_frame]") {
  const Eigen::Vector3d pivot(0.05, -0.02, 0.5);
  const Pose home = exampleHome();
  const UserFrame f(home, pivot);
  const Pose p = f.toBase(user(0, 0, 0, 2 * kDeg, -3 * kDeg, 4 * kDeg));
  CHECK((p.toBase(pivot) - home.toBase(pivot)).norm() < 1e-15);
  // R = Rz Ry Rx applied after home: about the FIXED base axes.
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(4 * kDeg, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-3 * kDeg, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix() *
                                   home.R();
  CHECK((p.R() - expected).norm() < 1e-15);
  // A pure translation moves the pivot (and the platform) by exactly that vector.
  const Pose t = f.toBase(user(0.01, 0.02, -0.03, 0, 0, 0));
  CHECK((t.position - home.position - Eigen::Vector3d(0.01, 0.02, -0.03)).norm() < 1e-15);
  CHECK(rotationDistance(t, home) < 1e-15);
}

TEST_CASE("User frame: offset translates and rotates about the pivot after the current rotation",
          "[trajectory][user_frame]") {
  const Eigen::Vector3d pivot(0, 0, 0.5);
  const UserFrame f(exampleHome(), pivot);
  const UserPose u = user(0.01, 0.02, 0.03, 1 * kDeg, 2 * kDeg, 3 * kDeg);
  const UserPose by = user(-0.005, 0.001, 0.002, 0.5 * kDeg, -0.2 * kDeg, 0.1 * kDeg);
  const UserPose o = f.offset(u, by);
  CHECK((o.translation - (u.translation + by.translation)).norm() < 1e-16);
  // Same as rotating the pose toBase(u) about its pivot by the offset's rotation, then
  // translating: the definition of a relative move.
  const Pose at_u = f.toBase(u);
  const Pose expected =
      poseFromPivotMotion(at_u, pivot, by.translation,
                          fromFixedXYZ({by.rotation.x(), by.rotation.y(), by.rotation.z()}));
  CHECK(poseError(f.toBase(o), expected) < 1e-14);
  // About one axis the angles add; about several they do not (non-commuting rotations).
  const UserPose single = f.offset(user(0, 0, 0, 0, 0, 3 * kDeg), user(0, 0, 0, 0, 0, 2 * kDeg));
  CHECK(single.rotation.z() == Approx(5 * kDeg).epsilon(1e-12));
  CHECK(std::abs(o.rotation.x() - (u.rotation.x() + by.rotation.x())) > 1e-7);
  // The zero offset changes nothing.
  const UserPose same = f.offset(u, UserPose{});
  CHECK((same.rotation - u.rotation).norm() < 1e-15);
  CHECK((same.translation - u.translation).norm() == 0);
}

TEST_CASE("User frame: a new pivot moves the user origin, the platform pose stays the same",
          "[trajectory][user_frame]") {
  const Pose home = exampleHome();
  const Eigen::Vector3d pivot1(0, 0, 0.5), pivot2(0.1, -0.05, 0.8);
  const UserFrame f1(home, pivot1), f2(home, pivot2);
  const Pose p = f1.toBase(user(0.02, -0.01, 0.005, 1 * kDeg, -2 * kDeg, 0.5 * kDeg));
  const UserPose u1 = f1.fromBase(p), u2 = f2.fromBase(p);
  // Rotation angles do not depend on the pivot; the translation is that of the other point
  // of the platform: t2 - t1 = (R - R_home) (pivot2 - pivot1).
  CHECK((u1.rotation - u2.rotation).norm() < 1e-15);
  CHECK((u2.translation - u1.translation - (p.R() - home.R()) * (pivot2 - pivot1)).norm() < 1e-15);
  CHECK((u2.translation - u1.translation).norm() > 1e-4);
  CHECK(poseError(f2.toBase(u2), p) < 1e-14);
  // At home every pivot gives the origin.
  CHECK(f2.fromBase(home).translation.norm() < 1e-15);
}

TEST_CASE("User frame: non-finite home or pivot is refused", "[trajectory][user_frame]") {
  Pose bad = exampleHome();
  bad.position.x() = NAN;
  CHECK_THROWS_AS(UserFrame(bad, Eigen::Vector3d::Zero()), std::invalid_argument);
  CHECK_THROWS_AS(UserFrame(exampleHome(), Eigen::Vector3d(0, INFINITY, 0)), std::invalid_argument);
  Pose unnormalised = exampleHome();
  unnormalised.rotation.coeffs() *= 2;
  CHECK_THROWS_AS(UserFrame(unnormalised, Eigen::Vector3d::Zero()), std::invalid_argument);
  CHECK_FALSE(user(0, NAN, 0, 0, 0, 0).finite());
  CHECK(user(0, 0, 0, 0, 0, 0).finite());
}
