// S-curve profile and straight-line pose move: limits never exceeded, endpoints exact,
// velocities consistent with positions.
#include "hexapod/trajectory/move.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod;
using namespace hexapod::trajectory;

namespace {

// Samples densely and checks the limits (with a little slack for rounding) and continuity.
void checkProfile(double distance, const Limits& l) {
  const ScurveProfile p(distance, l);
  const double T = p.duration();
  const double h = T / 20000.0;
  double prev_v = 0, prev_a = 0, prev_p = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double t = i * h;
    const ScalarSample s = p.sample(t);
    CHECK(s.velocity <= l.velocity * (1 + 1e-9));
    CHECK(s.velocity >= -1e-12);
    CHECK(std::abs(s.acceleration) <= l.acceleration * (1 + 1e-9));
    CHECK(std::abs(s.jerk) <= l.jerk * (1 + 1e-9));
    CHECK(s.position >= prev_p - 1e-15);  // monotonic
    if (i > 0) {
      // Finite differences agree with the analytic derivatives (continuity of p, v, a).
      CHECK(std::abs((s.position - prev_p) / h - 0.5 * (s.velocity + prev_v)) <=
            1e-6 * l.velocity + l.jerk * h * h);
      CHECK(std::abs(s.acceleration - prev_a) <= l.jerk * h * (1 + 1e-6));
      CHECK(std::abs(s.velocity - prev_v) <= l.acceleration * h * (1 + 1e-6));
    }
    prev_p = s.position;
    prev_v = s.velocity;
    prev_a = s.acceleration;
  }
  const ScalarSample end = p.sample(T);
  CHECK(end.position == distance);
  CHECK(end.velocity == 0);
  CHECK(p.sample(T + 1).position == distance);
  CHECK(p.sample(0).position == 0);
  CHECK(p.sample(-1).position == 0);
}

}  // namespace

TEST_CASE("S-curve respects velocity, acceleration and jerk limits in every regime",
          "[trajectory]") {
  const Limits l{0.02, 0.05, 0.5};
  SECTION("cruise reached") { checkProfile(0.1, l); }
  SECTION("no cruise, acceleration limit reached") { checkProfile(0.012, l); }
  SECTION("neither velocity nor acceleration limit reached") { checkProfile(1e-4, l); }
  SECTION("velocity limit below a^2 / j") { checkProfile(0.05, Limits{0.002, 0.05, 0.5}); }
  SECTION("tiny move") { checkProfile(5e-9, l); }
}

TEST_CASE("S-curve is time optimal where the limits are reached", "[trajectory]") {
  const Limits l{0.02, 0.05, 0.5};
  const ScurveProfile p(0.1, l);
  CHECK(p.peakVelocity() == Approx(0.02));
  CHECK(p.peakAcceleration() == Approx(0.05));
  // T = D/V + V/A + A/J for a profile that reaches every limit.
  CHECK(p.duration() == Approx(0.1 / 0.02 + 0.02 / 0.05 + 0.05 / 0.5));
  const ScurveProfile zero(0.0, l);
  CHECK(zero.duration() == 0);
  CHECK(zero.sample(1.0).position == 0);
  CHECK_THROWS_AS(ScurveProfile(-1, l), std::invalid_argument);
  CHECK_THROWS_AS(ScurveProfile(1, Limits{0, 1, 1}), std::invalid_argument);
}

TEST_CASE("Point-to-point move: straight pivot line, slerp, exact ends, limits per axis",
          "[trajectory]") {
  Pose start;
  start.position = Eigen::Vector3d(0.01, -0.02, 1.0);
  start.rotation = fromFixedXYZ({0.001, -0.002, 0.003});
  const Eigen::Vector3d pivot(0, 0, 0.5);
  const Pose goal =
      poseFromPivotMotion(start, pivot, Eigen::Vector3d(0.05, -0.03, 0.02),
                          fromFixedXYZ({0.5 * M_PI / 180, -0.3 * M_PI / 180, 0.2 * M_PI / 180}));
  MoveLimits lim;
  lim.translation = {0.02, 0.05, 0.5};
  lim.rotation = {0.002, 0.01, 0.1};
  const PointToPointMove move(start, goal, pivot, lim);
  const double T = move.duration();
  REQUIRE(T > 0);

  const PoseSample s0 = move.sample(0);
  CHECK(s0.pose.position == start.canonical().position);
  CHECK(s0.pose.rotation.coeffs() == start.canonical().rotation.coeffs());
  const PoseSample s1 = move.sample(T);
  CHECK(s1.done);
  CHECK(s1.pose.position == goal.canonical().position);
  CHECK(s1.pose.rotation.coeffs() == goal.canonical().rotation.coeffs());
  CHECK(s1.velocity.norm() == 0);

  const Eigen::Vector3d c0 = start.toBase(pivot), c1 = goal.toBase(pivot);
  const double h = T / 4000;
  PoseSample prev = s0;
  for (int i = 1; i <= 4000; ++i) {
    const PoseSample s = move.sample(i * h);
    // The pivot stays on the segment c0 -> c1 at fraction s.
    const Eigen::Vector3d c = s.pose.toBase(pivot);
    CHECK((c - (c0 + s.s * (c1 - c0))).norm() < 1e-12);
    // The rotation is the fraction s of the whole rotation.
    CHECK(rotationDistance(s.pose, start) ==
          Approx(s.s * rotationDistance(goal, start)).margin(1e-12));
    // Pivot speed and angular speed within their limits.
    const Eigen::Vector3d pivot_velocity =
        s.velocity.head<3>() + s.velocity.tail<3>().cross(s.pose.rotation * pivot);
    CHECK(pivot_velocity.norm() <= lim.translation.velocity * (1 + 1e-9));
    CHECK(s.velocity.tail<3>().norm() <= lim.rotation.velocity * (1 + 1e-9));
    CHECK(s.acceleration.tail<3>().norm() <= lim.rotation.acceleration * (1 + 1e-9));
    // The reported velocity is the derivative of the pose (central difference).
    if (i < 4000) {
      const PoseSample next = move.sample((i + 1) * h);
      const Vector6d fd = difference(next.pose, prev.pose) / (2 * h);
      CHECK((fd - s.velocity).norm() < 1e-6);
    }
    prev = s;
  }
}

TEST_CASE("Point-to-point move: no motion and pure rotation", "[trajectory]") {
  Pose p;
  p.position = Eigen::Vector3d(0, 0, 1);
  const PointToPointMove still(p, p, Eigen::Vector3d::Zero(), MoveLimits{});
  CHECK(still.duration() == 0);
  CHECK(still.sample(0.5).pose.position == p.position);
  Pose q = p;
  q.rotation = fromFixedXYZ({0, 0, 0.01});
  const PointToPointMove turn(p, q, Eigen::Vector3d(0, 0, 0.5), MoveLimits{});
  CHECK(turn.duration() > 0);
  CHECK(turn.sample(0.5 * turn.duration()).pose.position.norm() == Approx(1.0));
}
