#include "fixtures.hpp"
#include "hexapod/kinematics/validate.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

TEST_CASE("the paper's similar layout is singular at home and pure tilts",
          "[kinematics][validate]") {
  const LegSet s = examples::similarSensors().legs;
  const double sigma = 5e-9;
  CHECK(poseNoise(s, test::exampleHome(), sigma).condition > 1e8);
  for (const Eigen::Vector3d& ax : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                    Eigen::Vector3d(1, 1, 0).normalized()}) {
    for (double a : {1e-3, 0.1}) {
      Pose p = test::exampleHome();
      p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(a, ax));
      CHECK(poseNoise(s, p, sigma).condition > 1e8);
    }
  }
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  ws.max_rotation = 10 * M_PI / 180;
  const Conditioning c = evaluateConditioning(s, ws, sigma);
  CHECK(c.worst_condition > 1e8);
  CHECK(!std::isnan(c.position_noise_m));
  CHECK(c.position_noise_m > 1e-6);
  // Near-singular regular pose: micrometres from nanometres (design point 4, docs/kinematics.md).
  Pose p = test::exampleHome();
  p.rotation = fromFixedXYZ({0.0021, 0.0021, 0.003});
  const PoseNoise n = poseNoise(s, p, sigma);
  CHECK(n.position_noise_m > 1e-6);
  CHECK(n.rotation_noise_rad > 1e-4);
}

TEST_CASE("the crossed general layout and the actuators are well conditioned",
          "[kinematics][validate]") {
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  ws.max_rotation = 10 * M_PI / 180;
  const Conditioning g = evaluateConditioning(examples::generalSensors().legs, ws, 5e-9);
  CHECK(g.worst_condition < 5);
  CHECK(g.position_noise_m < 20e-9);
  CHECK(g.rotation_noise_rad < 20e-9);
  CHECK(g.poses > 50);
  const Conditioning a = evaluateConditioning(examples::actuators(), ws, 5e-9);
  CHECK(a.worst_condition < 5);
}

TEST_CASE("similarQCondition grows without bound on a circle", "[kinematics][validate]") {
  Points6 circle, offset;
  for (int n = 0; n < 6; ++n) {
    circle[n] = examples::polarPoint(1.0, 60.0 * n + 7.0);
    offset[n] = examples::polarPoint(n % 2 ? 1.0 : 1.001, 60.0 * n + 7.0);
  }
  CHECK(similarQCondition(0.7, circle) > 1e12);
  CHECK(similarQCondition(0.7, offset) < 1e6);
  SensorGeometry g = examples::generalSensors();
  CHECK_NOTHROW(validateSensorGeometry(g));
  g.legs.base[2] = g.legs.base[4];
  CHECK_THROWS_AS(validateSensorGeometry(g), GeometryError);
}
