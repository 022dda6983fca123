// The hexapod-kin request handlers (issue 2 section 3), called in-process.
#include "commands.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

using namespace hexapod;
using hexapod::kin::handleRequest;
using nlohmann::json;

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + "," + num(v.y()) + "," + num(v.z()) + "]";
}
std::string points3(const Points6& p) {
  std::string s = "[";
  for (int n = 0; n < 6; ++n) s += (n ? "," : "") + vec(p[n]);
  return s + "]";
}
std::string points2(const Points6& p) {
  std::string s = "[";
  for (int n = 0; n < 6; ++n)
    s += std::string(n ? "," : "") + "[" + num(p[n].x()) + "," + num(p[n].y()) + "]";
  return s + "]";
}
std::string poseJson(const Pose& p) {
  const auto& q = p.rotation;
  return "{\"position\":" + vec(p.position) + ",\"quaternion\":[" + num(q.w()) + "," + num(q.x()) +
         "," + num(q.y()) + "," + num(q.z()) + "]}";
}
std::string sixJson(const Vector6d& v) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + num(v(i));
  return s + "]";
}
std::string generalJson(const LegSet& l) {
  return "{\"layout\":\"general\",\"base_joints\":" + points3(l.base) +
         ",\"platform_joints\":" + points3(l.platform) + "}";
}
std::string similarJson(const SensorGeometry& g) {
  return "{\"layout\":\"similar\",\"mu\":" + num(g.mu) +
         ",\"base_joints\":" + points2(g.legs.base) + "}";
}
Pose poseOf(const json& v) {
  Pose p;
  const auto& pos = v.at("position");
  const auto& q = v.at("quaternion");
  p.position = {pos[0].get<double>(), pos[1].get<double>(), pos[2].get<double>()};
  p.rotation = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                  q[3].get<double>());
  return p;
}
bool isError(const std::string& line) { return json::parse(line).contains("error"); }

}  // namespace

TEST_CASE("hexapod-kin fk general: selected to 1e-12 with and without near",
          "[kinematics][tool][fk]") {
  const LegSet s = examples::generalSensors().legs;
  std::mt19937 rng(41);
  for (int k = 0; k < 30; ++k) {
    const Pose truth = k == 0 ? test::exampleHome() : test::randomPose(rng, 0.2, 10 * M_PI / 180);
    const std::string base =
        "{\"sensors\":" + generalJson(s) + ",\"lengths\":" + sixJson(legLengths(s, truth));
    for (const std::string& req :
         {base + "}", base + ",\"near\":" + poseJson(test::exampleHome()) + "}"}) {
      const json a = json::parse(handleRequest("fk", req));
      REQUIRE(!a.contains("error"));
      const int sel = static_cast<int>(a.at("selected").get<double>());
      const Pose p = poseOf(a.at("solutions").at(static_cast<std::size_t>(sel)));
      CHECK(test::positionError(p, truth) < 1e-12);
      CHECK(test::rotationError(p, truth) < 1e-12);
      CHECK(a.at("condition").get<double>() < 10);
    }
  }
}

TEST_CASE("hexapod-kin fk similar: 8 solutions, singular condition, errors",
          "[kinematics][tool][fk]") {
  const SensorGeometry g = examples::similarSensors();
  Pose truth = test::exampleHome();
  truth.position += Eigen::Vector3d(0.03, -0.02, 0.05);
  truth.rotation = fromFixedXYZ({0.05, -0.04, 0.06});
  const std::string req = "{\"sensors\":" + similarJson(g) +
                          ",\"lengths\":" + sixJson(legLengths(g.legs, truth)) +
                          ",\"near\":" + poseJson(truth) + "}";
  const json a = json::parse(handleRequest("fk", req));
  REQUIRE(!a.contains("error"));
  CHECK(a.at("solutions").size() == 8);
  const Pose p =
      poseOf(a.at("solutions").at(static_cast<std::size_t>(a.at("selected").get<double>())));
  CHECK(test::positionError(p, truth) < 1e-8);
  CHECK(test::rotationError(p, truth) < 1e-8);
  // Home: singular.
  const std::string home = "{\"sensors\":" + similarJson(g) +
                           ",\"lengths\":" + sixJson(legLengths(g.legs, test::exampleHome())) + "}";
  const json h = json::parse(handleRequest("fk", home));
  REQUIRE(!h.contains("error"));
  CHECK(h.at("condition").get<double>() > 1e8);
  // A circle of base joints: error naming cond(Q).
  std::string circle = "{\"sensors\":{\"layout\":\"similar\",\"mu\":0.7,\"base_joints\":[";
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector3d b = examples::polarPoint(1.0, 60.0 * n + 10);
    circle += std::string(n ? "," : "") + "[" + num(b.x()) + "," + num(b.y()) + "]";
  }
  circle += "]},\"lengths\":[1,1,1,1,1,1]}";
  const std::string e = handleRequest("fk", circle);
  CHECK(isError(e));
  CHECK(e.find("cond(Q)") != std::string::npos);
  // Inconsistent lengths.
  const std::string bad = "{\"sensors\":" + similarJson(g) + ",\"lengths\":[5,0.1,5,0.1,5,0.1]}";
  const std::string b = handleRequest("fk", bad);
  CHECK(b.find("nan") == std::string::npos);
  const json bv = json::parse(b);
  CHECK((bv.contains("error") || bv.at("solutions").empty()));
}

TEST_CASE("hexapod-kin: malformed requests get an error line", "[kinematics][tool]") {
  for (const std::string& line : std::vector<std::string>{
           "", "{", "[1,2]", "{\"sensors\": 3}", "{\"lengths\": [1,2,3]}",
           "{\"sensors\":{\"layout\":\"weird\"},\"lengths\":[1,1,1,1,1,1]}", "{\"a\":1,\"a\":2}",
           "{\"x\": NaN}", "{\"x\": 1e999}", "nul", std::string(200, '['), std::string(100000, '['),
           "{} trailing", "\xff\xfe", "{\"sensors\": \"\xff\"}"}) {
    for (const char* cmd : {"fk", "ik", "forces", "resolution"}) {
      const std::string out = handleRequest(cmd, line);
      CHECK(isError(out));
    }
  }
}

TEST_CASE("hexapod-kin ik and forces", "[kinematics][tool]") {
  const LegSet s = examples::generalSensors().legs;
  const LegSet act = examples::actuators();
  Pose p = test::exampleHome();
  p.rotation = fromFixedXYZ({0.01, 0.02, -0.03});
  const json a = json::parse(
      handleRequest("ik", "{\"sensors\":" + generalJson(s) + ",\"pose\":" + poseJson(p) + "}"));
  REQUIRE(a.contains("lengths"));
  const Vector6d l = legLengths(s, p);
  for (int n = 0; n < 6; ++n)
    CHECK(a.at("lengths")[static_cast<std::size_t>(n)].get<double>() == l(n));
  Vector6d fv;
  fv << 100, -200, 300, -400, 500, -600;
  const std::string req = "{\"sensors\":" + generalJson(s) +
                          ",\"actuators\":{\"base_joints\":" + points3(act.base) +
                          ",\"platform_joints\":" + points3(act.platform) +
                          "},\"pose\":" + poseJson(p) + ",\"virtual_forces\":" + sixJson(fv) + "}";
  const json f = json::parse(handleRequest("forces", req));
  REQUIRE(f.contains("actuator_forces"));
  Vector6d fa;
  for (int n = 0; n < 6; ++n)
    fa(n) = f.at("actuator_forces")[static_cast<std::size_t>(n)].get<double>();
  const Vector6d want = lengthJacobian(s, p).transpose() * fv;
  const Vector6d got = lengthJacobian(act, p).transpose() * fa;
  CHECK((got - want).norm() < 1e-9 * want.norm());
}

TEST_CASE("hexapod-kin resolution reproduces the design paper's Table 1",
          "[kinematics][tool][resolution]") {
  const LegSet legs = test::paper100mmLegs();
  Pose home;
  home.position = {0, 0, test::paper100mmHomeHeight()};
  const double deg = M_PI / 180;
  const std::string req = "{\"legs\":{\"base_joints\":" + points3(legs.base) +
                          ",\"platform_joints\":" + points3(legs.platform) +
                          "},\"home\":" + poseJson(home) +
                          ",\"pivot\":[0,0,0],\"steps\":[1e-4,1e-4,1e-4," + num(0.1 * deg) + "," +
                          num(0.1 * deg) + "," + num(0.1 * deg) + "]}";
  const json a = json::parse(handleRequest("resolution", req));
  REQUIRE(a.contains("table"));
  // Table 1 (mm). Its theta_Y column is only consistent with the leg directions when its
  // sense is reversed (moment vectors must be perpendicular to the legs): negated here.
  const double table1[6][6] = {{-0.0518, 0.0001, 0.0855, 0.0923, 0.0214, 0.0560},
                               {-0.0259, -0.0449, 0.0855, -0.0276, 0.0907, -0.0559},
                               {0.0260, 0.0449, 0.0855, -0.0647, 0.0693, 0.0560},
                               {-0.0259, 0.0449, 0.0855, -0.0647, -0.0692, -0.0559},
                               {0.0260, -0.0449, 0.0855, -0.0276, -0.0907, 0.0560},
                               {0.0519, 0.0001, 0.0855, 0.0923, -0.0214, -0.0559}};
  for (std::size_t n = 0; n < 6; ++n) {
    for (std::size_t i = 0; i < 6; ++i) {
      const double want = (i == 4 ? -1.0 : 1.0) * table1[n][i] * 1e-3;
      CHECK(a.at("table").at(n).at(i).get<double>() == Approx(want).margin(1.5e-7));
    }
  }
  // Exactness: a single step reproduces direct IK.
  Pose moved = rotateAboutPivot(
      home, Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * deg, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d::Zero());
  const Vector6d d = legLengths(legs, moved) - legLengths(legs, home);
  for (std::size_t n = 0; n < 6; ++n)
    CHECK(a.at("table")[n][4].get<double>() == d(static_cast<int>(n)));
}
