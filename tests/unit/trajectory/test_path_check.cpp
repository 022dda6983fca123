// Path check against deploy/geometry/example.pbtxt (crossed sensors) and paper_similar.pbtxt
// (the paper's similar layout, singular at home): strokes, the workspace box, conditioning,
// where on the path a limit is crossed, and refusals of malformed input.
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/trajectory/path_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace hexapod;
using namespace hexapod::trajectory;
using Catch::Matchers::Contains;

namespace {

constexpr double kDeg = M_PI / 180;

const HexapodGeometry& example() {
  static const HexapodGeometry g =
      loadGeometry(HEXAPOD_SOURCE_DIR "/deploy/geometry/example.pbtxt");
  return g;
}
const HexapodGeometry& similar() {
  static const HexapodGeometry g =
      loadGeometry(HEXAPOD_SOURCE_DIR "/deploy/geometry/paper_similar.pbtxt");
  return g;
}

WorkspaceLimits box(double half, double rot) {
  WorkspaceLimits w;
  w.translation_half_range = Eigen::Vector3d::Constant(half);
  w.max_rotation = rot;
  return w;
}

UserPose user(double x, double y, double z, double rx, double ry, double rz) {
  UserPose u;
  u.translation = Eigen::Vector3d(x, y, z);
  u.rotation = Eigen::Vector3d(rx, ry, rz);
  return u;
}

}  // namespace

TEST_CASE("designModelOf carries the geometry's legs and limits", "[trajectory][path_check]") {
  const HexapodGeometry& g = example();
  const design::DesignModel m = designModelOf(g);
  CHECK(m.actuators.name == "actuator");
  CHECK(m.sensors.name == "sensor");
  CHECK(m.actuators.max_length == g.limits.actuators.max_length);
  CHECK(m.sensors.min_length == g.limits.sensors.min_length);
  CHECK(m.sensors.leg_diameter == g.limits.sensors.leg_diameter);
  CHECK((m.actuators.legs.base[2] - g.actuators.base[2]).norm() == 0);
  CHECK((m.sensors.legs.platform[4] - g.sensors.legs.platform[4]).norm() == 0);
  CHECK((m.pivot - g.pivot).norm() == 0);
  CHECK((m.home.position - g.home.position).norm() == 0);
}

TEST_CASE("Path check: a move inside the workspace is accepted", "[trajectory][path_check]") {
  const HexapodGeometry& g = example();
  const PathChecker check(g, 1e3);
  const UserFrame frame(g.home, g.pivot);
  const WorkspaceLimits ws = box(0.2, 10 * kDeg);
  const auto m =
      makeMove(g.home, frame.toBase(user(0.05, 0, 0, 0.5 * kDeg, 0, 0)), g.pivot, MoveLimits{});
  CHECK_FALSE(check.checkMotion(*m, frame, ws).has_value());
  CHECK_FALSE(check.checkPose(g.home, frame, ws).has_value());
  CHECK_FALSE(check.checkPose(frame.toBase(user(-0.1, 0.1, 0.05, 2 * kDeg, -2 * kDeg, 3 * kDeg)),
                              frame, ws));
}

TEST_CASE("Path check: a path across a stroke limit is rejected where it crosses, naming the leg",
          "[trajectory][path_check]") {
  const HexapodGeometry& g = example();
  const PathChecker check(g, 1e3);
  const UserFrame frame(g.home, g.pivot);
  const WorkspaceLimits ws = box(1.0, 30 * kDeg);  // wider than the legs allow
  const Pose goal = frame.toBase(user(0, 0, 0.4, 0, 0, 0));
  // Both ends of the path are checked: the goal alone is out.
  const auto at_goal = check.checkPose(goal, frame, ws);
  REQUIRE(at_goal);
  CHECK_FALSE(at_goal->on_path);
  const auto m = makeMove(g.home, goal, g.pivot, MoveLimits{});
  const auto v = check.checkMotion(*m, frame, ws);
  REQUIRE(v);
  INFO(v->describe());
  CHECK(v->on_path);
  CHECK_THAT(v->limit, Contains("length reaches its max"));
  CHECK_THAT(at_goal->limit, Contains("m above its max"));
  CHECK((v->limit.rfind("actuator ", 0) == 0 || v->limit.rfind("sensor ", 0) == 0));
  CHECK(v->fraction > 0.05);
  CHECK(v->fraction < 0.95);
  CHECK(v->time == Approx(v->fraction * m->duration()));
  CHECK_THAT(v->describe(), Contains("% of the path") && Contains("t = ") && Contains("z "));
  // It is the crossing: just before it every leg is inside, at it one is at its bound.
  const design::DesignModel model = designModelOf(g);
  const bool actuator = v->limit.rfind("actuator ", 0) == 0;
  const int leg = std::stoi(v->limit.substr(actuator ? 9 : 7)) - 1;
  const LegSet& legs = actuator ? model.actuators.legs : model.sensors.legs;
  const double max_len = actuator ? model.actuators.max_length : model.sensors.max_length;
  const double len = legLengths(legs, m->sample(v->time).pose)(leg);
  CHECK(len > max_len);
  CHECK(len < max_len + 1e-6);
  CHECK_FALSE(check.checkPose(m->sample(v->time - 1e-3).pose, frame, ws));
  CHECK((v->where.translation - frame.fromBase(m->sample(v->time).pose).translation).norm() <
        1e-12);
  CHECK(v->where.translation.z() > 0.05);
  CHECK(v->where.translation.z() < 0.4);
}

TEST_CASE("Path check: the user's workspace box names the axis and the bound",
          "[trajectory][path_check]") {
  const HexapodGeometry& g = example();
  const PathChecker check(g, 1e3);
  const UserFrame frame(g.home, g.pivot);
  const WorkspaceLimits ws = box(0.02, 1 * kDeg);
  SECTION("translation") {
    const auto m =
        makeMove(g.home, frame.toBase(user(0, -0.03, 0, 0, 0, 0)), g.pivot, MoveLimits{});
    const auto v = check.checkMotion(*m, frame, ws);
    REQUIRE(v);
    CHECK_THAT(v->limit, Contains("workspace: pivot y") && Contains("+-20.000 mm"));
    CHECK(v->where.translation.y() == Approx(-0.02).margin(1e-6));
  }
  SECTION("rotation, about any axis") {
    const auto m =
        makeMove(g.home, frame.toBase(user(0, 0, 0, 1 * kDeg, 1 * kDeg, 0)), g.pivot, MoveLimits{});
    const auto v = check.checkMotion(*m, frame, ws);
    REQUIRE(v);
    CHECK_THAT(v->limit, Contains("workspace: rotation") && Contains("1.0000 deg"));
    CHECK(v->fraction == Approx(0.5).margin(0.2));
  }
}

TEST_CASE(
    "Path check: the similar sensor layout fails conditioning at home, the crossed one does not",
    "[trajectory][path_check]") {
  const WorkspaceLimits ws = box(0.2, 10 * kDeg);
  {
    const HexapodGeometry& g = similar();
    const PathChecker check(g, 1e3);
    const UserFrame frame(g.home, g.pivot);
    const auto v = check.checkPose(g.home, frame, ws);
    REQUIRE(v);
    CHECK_THAT(v->limit, Contains("sensor conditioning") && Contains("singular"));
    // Away from the singular set (tilt + yaw) it is usable; a path from one tilt+yaw to the
    // opposite tilt passes a pure yaw, singular again, half way.
    const Pose a = frame.toBase(user(0, 0, 0, 2 * kDeg, 0, 2 * kDeg));
    const Pose b = frame.toBase(user(0, 0, 0, -2 * kDeg, 0, 2 * kDeg));
    const double cond_a = conditionNumber(lengthJacobian(g.sensors.legs, a));
    INFO("condition at a tilt + yaw " << cond_a);
    REQUIRE(std::isfinite(cond_a));
    const PathChecker loose(g, 2 * cond_a);
    CHECK_FALSE(loose.checkPose(a, frame, ws));
    const auto m = makeMove(a, b, g.pivot, MoveLimits{});
    const auto on_path = loose.checkMotion(*m, frame, ws);
    REQUIRE(on_path);
    CHECK_THAT(on_path->limit, Contains("sensor conditioning"));
    CHECK(on_path->fraction > 0.1);
    CHECK(on_path->fraction < 0.5);
  }
  {
    const HexapodGeometry& g = example();
    const PathChecker check(g, 10);
    CHECK_FALSE(check.checkPose(g.home, UserFrame(g.home, g.pivot), ws));
  }
}

TEST_CASE("Path check: malformed input is a violation or an exception, never a crash",
          "[trajectory][path_check]") {
  const HexapodGeometry& g = example();
  CHECK_THROWS_AS(PathChecker(g, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(PathChecker(g, NAN), std::invalid_argument);
  const PathChecker check(g, 1e3);
  const UserFrame frame(g.home, g.pivot);
  Pose bad = g.home;
  bad.position.z() = NAN;
  const auto v = check.checkPose(bad, frame, box(0.2, 0.1));
  REQUIRE(v);
  CHECK_THAT(v->limit, Contains("not finite"));
  const auto unset = check.checkPose(g.home, frame, WorkspaceLimits{});
  REQUIRE(unset);
  CHECK_THAT(unset->limit, Contains("workspace limits are not set"));
  // A zero-length motion is one pose.
  const auto still = makeMove(g.home, g.home, g.pivot, MoveLimits{});
  CHECK_FALSE(check.checkMotion(*still, frame, box(0.2, 0.1)));
}

TEST_CASE("Path check: random poses and moves never crash and far ones are refused",
          "[trajectory][path_check][fuzz]") {
  const HexapodGeometry& g = example();
  const PathChecker check(g, 1e3);
  const UserFrame frame(g.home, g.pivot);
  const WorkspaceLimits ws = box(0.2, 10 * kDeg);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, outside = 0;
  for (int i = 0; i < 300; ++i) {
    const double scale = i % 3 == 0 ? 1.0 : 0.1;  // some far outside every limit
    UserPose a = user(u(rng) * scale, u(rng) * scale, u(rng) * scale, u(rng) * scale,
                      u(rng) * scale, u(rng) * scale);
    if (i % 50 == 7) a.translation.y() = NAN;
    const auto v = check.checkPose(frame.toBase(a), frame, ws);
    (v ? outside : inside)++;
    if (v) CHECK_FALSE(v->limit.empty());
    if (!a.finite()) CHECK(v.has_value());
    if (a.translation.cwiseAbs().maxCoeff() > 0.2) CHECK(v.has_value());
    if (i % 10 == 0 && a.finite()) {
      const auto m = makeMove(g.home, frame.toBase(a), g.pivot, MoveLimits{});
      const auto on_path = check.checkMotion(*m, frame, ws);
      // A path is never better than its end.
      if (v) CHECK(on_path.has_value());
      if (on_path) CHECK(on_path->fraction <= 1.0);
    }
  }
  CHECK(inside > 20);
  CHECK(outside > 20);
}
