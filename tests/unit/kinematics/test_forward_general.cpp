#include "fixtures.hpp"
#include "hexapod/kinematics/forward.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

namespace {
std::vector<Pose> testPoses() {
  std::vector<Pose> poses;
  const Pose home = test::exampleHome();
  poses.push_back(home);
  for (double a : {1e-6, -1e-6, 3e-6}) {  // microradian tilts
    for (int ax = 0; ax < 3; ++ax) {
      Pose p = home;
      p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(ax)));
      poses.push_back(p);
    }
  }
  const double deg10 = 10 * M_PI / 180;
  for (int i = -1; i <= 1; i += 2) {  // extremes of the workspace
    for (int j = -1; j <= 1; j += 2) {
      Pose p = home;
      p.position += Eigen::Vector3d(0.2 * i, 0.2 * j, 0.2 * i * j);
      p.rotation = fromFixedXYZ({deg10 * i, deg10 * j, -deg10 * i});
      poses.push_back(p);
    }
  }
  std::mt19937 rng(21);
  for (int k = 0; k < 200; ++k) poses.push_back(test::randomPose(rng, 0.2, deg10));
  return poses;
}
}  // namespace

TEST_CASE("general FK from home converges to 1e-12 m / rad", "[kinematics][fk][general]") {
  const SensorGeometry g = examples::generalSensors();
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  const GeneralForwardKinematics fk(g.legs, ws);
  for (const Pose& truth : testPoses()) {
    const FkResult r = fk.track(legLengths(g.legs, truth), ws.home);
    REQUIRE(r.ok());
    CHECK(test::positionError(r.pose(), truth) < 1e-12);
    CHECK(test::rotationError(r.pose(), truth) < 1e-12);
    CHECK(r.condition < 10);
  }
}

TEST_CASE("general FK tracks a sweep from the previous pose", "[kinematics][fk][general]") {
  const SensorGeometry g = examples::generalSensors();
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  const GeneralForwardKinematics fk(g.legs, ws);
  Pose prev = ws.home;
  for (int k = 0; k <= 400; ++k) {
    const double t = k / 400.0;
    Pose truth = ws.home;
    truth.position +=
        Eigen::Vector3d(0.2 * std::sin(2 * M_PI * t), 0.1 * std::cos(6 * t), 0.05 * t);
    truth.rotation = fromFixedXYZ({0.17 * std::sin(4 * t), -0.1 * t, 0.17 * std::cos(3 * t) - 0.1});
    const FkResult r = fk.track(legLengths(g.legs, truth), prev, false);
    REQUIRE(r.ok());
    CHECK(test::positionError(r.pose(), truth) < 1e-12);
    CHECK(test::rotationError(r.pose(), truth) < 1e-12);
    prev = r.pose();
  }
}

TEST_CASE("general FK global start-up solve", "[kinematics][fk][general][global]") {
  const SensorGeometry g = examples::generalSensors();
  int checked = 0;
  for (const Pose& truth : testPoses()) {
    if (++checked > 40) break;
    const Vector6d l = legLengths(g.legs, truth);
    const GeneralForwardKinematics fk(g.legs, defaultWorkspace(g.legs, l));
    const FkResult r = fk.solveGlobal(l);
    REQUIRE(r.ok());
    CHECK(test::positionError(r.pose(), truth) < 1e-12);
    CHECK(test::rotationError(r.pose(), truth) < 1e-12);
  }
  // A workspace holding two assemblies (the mirror image below the base) is ambiguous.
  const Pose truth = test::exampleHome();
  const Vector6d l = legLengths(g.legs, truth);
  WorkspaceBox huge;
  huge.home.position = Eigen::Vector3d::Zero();
  huge.translation_half_range = Eigen::Vector3d::Constant(2.0);
  huge.max_rotation = 0.3;
  // The planar layout's mirror image (z -> -z) has the same lengths and lies in this box.
  const GeneralForwardKinematics both(g.legs, huge);
  const FkResult amb = both.solveGlobal(l);
  CHECK_FALSE(amb.ok());
  CHECK(amb.error == FkError::Ambiguous);
  CHECK(amb.solutions.size() >= 2);
  // Inconsistent lengths: no solution, never NaN.
  const GeneralForwardKinematics fk(g.legs, defaultWorkspace(g.legs, l));
  const FkResult none = fk.solveGlobal(l * 5.0);
  CHECK_FALSE(none.ok());
  for (const auto& s : none.solutions) CHECK(s.pose.position.allFinite());
  const FkResult nan = fk.track(Vector6d::Constant(std::nan("")), truth);
  CHECK_FALSE(nan.ok());
}

TEST_CASE("ForwardKinematics dispatches on the layout", "[kinematics][fk]") {
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  Pose truth = ws.home;
  truth.position += Eigen::Vector3d(0.01, 0.02, -0.03);
  truth.rotation = fromFixedXYZ({0.02, -0.03, 0.04});
  for (const SensorGeometry& g : {examples::generalSensors(), examples::similarSensors()}) {
    const ForwardKinematics fk(g, ws);
    const Vector6d l = legLengths(g.legs, truth);
    const FkResult r = fk.solve(l, truth);
    REQUIRE(r.ok());
    CHECK(test::positionError(r.pose(), truth) < 1e-9);
    CHECK(test::rotationError(r.pose(), truth) < 1e-9);
    CHECK(fk.solve(l).ok());
  }
}
