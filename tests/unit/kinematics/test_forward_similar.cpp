#include "fixtures.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/validate.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;

namespace {
bool allFinite(const FkResult& r) {
  for (const auto& s : r.solutions) {
    if (!s.pose.position.allFinite() || !s.pose.rotation.coeffs().allFinite() ||
        !std::isfinite(s.residual))
      return false;
  }
  return !std::isnan(r.condition);
}
// Regular poses: the rotation axis neither horizontal nor vertical (design point 4,
// docs/kinematics.md).
Pose regularPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose p = test::exampleHome();
  p.position += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
  const double tilt = 0.02 + 0.15 * std::abs(u(rng)),
               yaw = (0.02 + 0.15 * std::abs(u(rng))) * (u(rng) > 0 ? 1 : -1);
  const double az = M_PI * u(rng);
  p.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(az), std::sin(az), 0)));
  return p;
}
}  // namespace

TEST_CASE("similar FK: 8 real solutions at regular poses, nearest selected to 1e-8",
          "[kinematics][fk][similar]") {
  const SensorGeometry g = examples::similarSensors();
  const SimilarForwardKinematics fk(g);
  std::mt19937 rng(11);
  for (int k = 0; k < 200; ++k) {
    const Pose truth = regularPose(rng);
    const Vector6d l = legLengths(g.legs, truth);
    Vector6d d;
    d << 1e-3, -1e-3, 5e-4, 1e-3, -1e-3, 1e-3;
    const Pose near = retract(truth, d);  // a previous estimate 1 mm / 1 mrad off
    const FkResult r = fk.solve(l, near);
    REQUIRE(r.ok());
    CHECK(r.solutions.size() == 8);
    CHECK(allFinite(r));
    CHECK(test::positionError(r.pose(), truth) < 1e-8);
    CHECK(test::rotationError(r.pose(), truth) < 1e-8);
    CHECK(r.solutions[static_cast<std::size_t>(r.selected)].residual < 1e-12);
    // The control-loop path selects the same pose.
    const FkResult t = fk.track(l, near, true);
    REQUIRE(t.ok());
    CHECK(t.solutions.size() == 8);
    CHECK(test::positionError(t.pose(), truth) < 1e-8);
    CHECK(test::rotationError(t.pose(), truth) < 1e-8);
    CHECK(t.condition == Approx(r.condition).epsilon(1e-6));
  }
}

TEST_CASE("similar FK: the dual solution is listed and distinguished by the reference",
          "[kinematics][fk][similar]") {
  const SensorGeometry g = examples::similarSensors();
  const SimilarForwardKinematics fk(g);
  Pose truth = test::exampleHome();
  truth.rotation = fromFixedXYZ({0.002, 0.001, 0.003});
  const FkResult r = fk.solve(legLengths(g.legs, truth), truth);
  REQUIRE(r.ok());
  // Same tilt, opposite yaw, platform above the base: a few mm / mrad away.
  int close = 0;
  for (const auto& s : r.solutions) {
    if (test::positionError(s.pose, truth) < 0.05 && test::rotationError(s.pose, truth) < 0.05)
      ++close;
  }
  CHECK(close >= 2);
  CHECK(test::rotationError(r.pose(), truth) < 1e-8);
}

TEST_CASE("similar FK: singular poses report condition > 1e8",
          "[kinematics][fk][similar][singular]") {
  const SensorGeometry g = examples::similarSensors();
  const SimilarForwardKinematics fk(g);
  std::vector<Pose> poses;
  poses.push_back(test::exampleHome());
  for (double a : {1e-6, 1e-3, 0.05}) {
    for (const Eigen::Vector3d& ax :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.6, 0.8, 0)}) {
      Pose p = test::exampleHome();
      p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(a, ax));
      p.position += Eigen::Vector3d(0.01, -0.02, 0.03);
      poses.push_back(p);
    }
  }
  for (const Pose& p : poses) {
    const FkResult r = fk.solve(legLengths(g.legs, p), p);
    CHECK(allFinite(r));
    REQUIRE(r.ok());
    CHECK(r.condition > 1e8);
    const FkResult t = fk.track(legLengths(g.legs, p), p, true);
    REQUIRE(t.ok());
    CHECK(t.condition > 1e8);
  }
}

TEST_CASE("similar geometry checks: conics, mu, coincident joints",
          "[kinematics][fk][similar][validate]") {
  auto onConic = [](double ax, double by, double mu) {
    std::array<Eigen::Vector2d, 6> xy;
    for (int n = 0; n < 6; ++n) {
      const double t = (40.0 + 57.0 * n) * M_PI / 180.0;
      xy[n] = Eigen::Vector2d(ax * std::cos(t) + 0.1, by * std::sin(t) - 0.05);
    }
    return makeSimilarGeometry(mu, xy);
  };
  for (const auto& g : {onConic(1.0, 1.0, 0.7), onConic(1.2, 0.8, 0.7), onConic(0.05, 0.03, 0.5)}) {
    try {
      SimilarForwardKinematics fk(g);
      FAIL("conic accepted");
    } catch (const GeometryError& e) {
      CHECK(std::string(e.what()).find("cond(Q)") != std::string::npos);
    }
  }
  // Hyperbola and line pair are conics too.
  {
    std::array<Eigen::Vector2d, 6> xy;
    const double s[6] = {-1.0, -0.5, 0.3, 0.7, 1.1, 1.6};
    for (int n = 0; n < 6; ++n)
      xy[n] = Eigen::Vector2d(std::cosh(s[n]) * (n % 2 ? 1 : -1), std::sinh(s[n]));
    CHECK_THROWS_AS(SimilarForwardKinematics(makeSimilarGeometry(0.7, xy)), GeometryError);
  }
  const SensorGeometry ok = examples::similarSensors();
  std::array<Eigen::Vector2d, 6> xy;
  for (int n = 0; n < 6; ++n) xy[n] = ok.legs.base[n].head<2>();
  CHECK_THROWS_WITH(SimilarForwardKinematics(makeSimilarGeometry(1.0, xy)), Catch::Contains("mu"));
  CHECK_THROWS_WITH(SimilarForwardKinematics(makeSimilarGeometry(1.0005, xy)),
                    Catch::Contains("mu"));
  CHECK_THROWS_WITH(SimilarForwardKinematics(makeSimilarGeometry(0.0, xy)), Catch::Contains("mu"));
  CHECK_THROWS_WITH(SimilarForwardKinematics(makeSimilarGeometry(-0.5, xy)), Catch::Contains("mu"));
  auto same = xy;
  same[3] = same[1];
  CHECK_THROWS_WITH(SimilarForwardKinematics(makeSimilarGeometry(0.7, same)),
                    Catch::Contains("coincide"));
  const SimilarForwardKinematics fk(ok);
  CHECK(fk.qCondition() > 10);
  CHECK(fk.qCondition() < 1e6);
}

TEST_CASE("similar FK: inconsistent lengths give no solution, never NaN",
          "[kinematics][fk][similar]") {
  const SensorGeometry g = examples::similarSensors();
  const SimilarForwardKinematics fk(g);
  const Vector6d l0 = legLengths(g.legs, test::exampleHome());
  std::vector<Vector6d> bad;
  // (l0 * 3 is consistent: the platform 3 m up with a 57 deg yaw.)
  bad.push_back(l0 * 0.01);
  Vector6d l = l0;
  l(0) += 0.5;
  bad.push_back(l);
  l = l0;
  l(2) = 0.1;
  l(5) = 2.5;
  bad.push_back(l);
  bad.push_back(Vector6d::Constant(std::numeric_limits<double>::quiet_NaN()));
  bad.push_back(Vector6d::Constant(std::numeric_limits<double>::infinity()));
  bad.push_back(Vector6d::Zero());
  for (const auto& b : bad) {
    const FkResult r = fk.solve(b);
    CHECK(allFinite(r));
    CHECK_FALSE(r.ok());
    CHECK(r.error != FkError::None);
    const FkResult t = fk.track(b, test::exampleHome());
    CHECK(allFinite(t));
    CHECK_FALSE(t.ok());
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    Vector6d r;
    for (int i = 0; i < 6; ++i) r(i) = u(rng);
    const FkResult res = fk.solve(r);
    CHECK(allFinite(res));
    for (const auto& s : res.solutions) CHECK(s.residual < 1e-5);
  }
}

TEST_CASE("similar FK start-up rule: above the base, inside the workspace, nearest home",
          "[kinematics][fk][similar]") {
  const SensorGeometry g = examples::similarSensors();
  WorkspaceBox ws;
  ws.home = test::exampleHome();
  const SimilarForwardKinematics fk(g, ws);
  Pose truth = test::exampleHome();
  truth.position += Eigen::Vector3d(0.0, 0.0, 0.05);
  truth.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 1, 1).normalized()));
  const FkResult r = fk.solve(legLengths(g.legs, truth));
  REQUIRE(r.ok());
  CHECK(r.pose().position.z() > 0);
  CHECK(ws.contains(r.pose()));
  CHECK(r.solutions.size() == 8);
}

TEST_CASE("similar FK over varied layouts: regular poses to 1e-8, singular poses > 1e8",
          "[kinematics][fk][similar]") {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int gi = 0; gi < 8; ++gi) {
    const double scale = gi % 3 == 0 ? 0.05 : (gi % 3 == 1 ? 1.0 : 2.0);
    const double mu = gi < 4 ? 0.5 + 0.1 * gi : 1.2 + 0.1 * gi;
    std::array<Eigen::Vector2d, 6> xy;
    for (int n = 0; n < 6; ++n) {
      const double a = (n * 60 + 15 * u(rng)) * M_PI / 180;
      const double r = scale * (gi % 2 ? 1.0 + 1e-3 * (n % 2) : 1.0 + 0.1 * u(rng));
      xy[n] = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
    const SensorGeometry g = makeSimilarGeometry(mu, xy);
    const SimilarForwardKinematics fk(g);
    INFO("layout " << gi << " mu " << mu << " scale " << scale << " cond(Q) " << fk.qCondition());
    for (int k = 0; k < 60; ++k) {
      Pose truth;
      truth.position = scale * Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 1.0 + 0.2 * u(rng));
      const int kind = k % 5;  // 0 regular, 1 home, 2 pure tilt, 3 pure yaw, 4 regular
      const double a = std::pow(10.0, -6 + 5 * std::abs(u(rng)));
      const double az = M_PI * u(rng);
      if (kind == 0 || kind == 4) {
        truth.rotation =
            Eigen::Quaterniond(
                Eigen::AngleAxisd(0.02 + 0.15 * std::abs(u(rng)), Eigen::Vector3d::UnitZ())) *
            Eigen::Quaterniond(Eigen::AngleAxisd(0.02 + 0.15 * std::abs(u(rng)),
                                                 Eigen::Vector3d(std::cos(az), std::sin(az), 0)));
      } else if (kind == 2) {
        truth.rotation = Eigen::Quaterniond(
            Eigen::AngleAxisd(a, Eigen::Vector3d(std::cos(az), std::sin(az), 0)));
      } else if (kind == 3) {
        truth.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
      }
      const Vector6d l = legLengths(g.legs, truth);
      const FkResult r = fk.solve(l, truth);
      const FkResult t = fk.track(l, truth, true);
      REQUIRE(r.ok());
      REQUIRE(t.ok());
      CHECK(allFinite(r));
      if (kind == 0 || kind == 4) {
        CHECK(r.solutions.size() == 8);
        CHECK(test::positionError(r.pose(), truth) < 1e-8 * std::max(scale, 1.0));
        CHECK(test::rotationError(r.pose(), truth) < 1e-8);
        CHECK(test::positionError(t.pose(), truth) < 1e-8 * std::max(scale, 1.0));
        CHECK(r.condition < 1e8);
      } else {
        CHECK(r.condition > 1e8);
        CHECK(t.condition > 1e8);
      }
    }
  }
}
