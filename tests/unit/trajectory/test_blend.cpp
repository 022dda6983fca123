// Blends: a new goal during a move. At the switch the setpoint, velocity and acceleration
// are continuous; sampled velocity / acceleration / jerk (finite differences at 1 kHz) stay
// within the limits across the switch and to the end; the blend ends at rest exactly at the
// new goal.
#include "hexapod/trajectory/motion.hpp"
#include "motion_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod;
using namespace hexapod::trajectory;
using hexapod::trajectory::test::excess;
using hexapod::trajectory::test::poseError;
using hexapod::trajectory::test::sampledExtremes;

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kTol = 1e-4;  // finite-difference rounding, as in test_motion.cpp
const Eigen::Vector3d kPivot(0, 0, 0.5);

Pose home() {
  Pose p;
  p.position = Eigen::Vector3d(0, 0, 1.0);
  return p;
}

Pose at(double x, double y, double z, double rx, double ry, double rz) {
  return poseFromPivotMotion(home(), kPivot, Eigen::Vector3d(x, y, z), fromFixedXYZ({rx, ry, rz}));
}

// Blends `current` at t_now towards `goal` and checks everything the header promises.
std::shared_ptr<const Motion> checkBlend(std::shared_ptr<const Motion> current, double t_now,
                                         const Pose& goal, const MoveLimits& lim) {
  std::shared_ptr<const Motion> b = makeBlend(current, t_now, goal, kPivot, lim);
  const PoseSample was = current->sample(t_now), now = b->sample(0);
  CHECK(poseError(now.pose, was.pose) < 1e-15);
  CHECK((now.velocity - was.velocity).norm() < 1e-15);
  CHECK((now.acceleration - was.acceleration).norm() < 1e-15);
  auto joined = [&](double t) {
    return t < 0 ? current->sample(t_now + t).pose : b->sample(t).pose;
  };
  const auto e = sampledExtremes(joined, kPivot, -0.1, b->duration() + 0.01);
  INFO("excess over the limits " << excess(e, lim) << " (vt " << e.vt << " at " << e.at << " jt "
                                 << e.jt << " vr " << e.vr << " ar " << e.ar << " jr " << e.jr
                                 << ")");
  CHECK(excess(e, lim) < kTol);
  const auto tail = sampledExtremes(joined, kPivot, b->duration(), b->duration() + 0.01);
  CHECK(tail.vt == 0);
  CHECK(tail.vr == 0);
  CHECK(b->sample(b->duration()).done);
  CHECK(poseError(b->sample(b->duration()).pose, goal.canonical()) == 0);
  CHECK(poseError(b->goal(), goal.canonical()) == 0);
  // Just before the end it is already there to within rounding: no jump onto the goal.
  CHECK(poseError(b->sample(b->duration() - 1e-6).pose, goal) < 1e-12);
  // The reported velocity agrees with the poses everywhere, across the switch too.
  for (double t : {0.0, b->duration() * 0.1, b->duration() * 0.5, b->duration() * 0.9}) {
    const double h = 1e-6;
    const Vector6d fd = difference(b->sample(t + h).pose, b->sample(std::max(0.0, t - h)).pose) /
                        (t + h - std::max(0.0, t - h));
    CHECK((fd - b->sample(t).velocity).norm() < 1e-8);
  }
  return b;
}

}  // namespace

TEST_CASE("Blend to a new goal during every phase of a move", "[trajectory][blend]") {
  const MoveLimits lim;
  const std::shared_ptr<const Motion> m =
      makeMove(home(), at(0.05, 0, 0, 0.5 * kDeg, 0, 0), kPivot, lim);
  const Pose sideways = at(0.02, 0.03, -0.01, 0, 0.3 * kDeg, 0.2 * kDeg);
  SECTION("accelerating") { checkBlend(m, 0.3, sideways, lim); }
  SECTION("cruising") { checkBlend(m, m->duration() / 2, sideways, lim); }
  SECTION("decelerating") { checkBlend(m, m->duration() - 0.4, sideways, lim); }
  SECTION("further along the same line") {
    checkBlend(m, m->duration() / 2, at(0.08, 0, 0, 0.8 * kDeg, 0, 0), lim);
  }
  SECTION("back where it came from") { checkBlend(m, m->duration() / 2, home(), lim); }
  SECTION("onto the point it is passing") {
    checkBlend(m, m->duration() / 2, m->sample(m->duration() / 2).pose, lim);
  }
  SECTION("a blend of a blend") {
    auto b = checkBlend(m, m->duration() / 3, sideways, lim);
    checkBlend(b, b->duration() / 3, at(-0.01, 0.01, 0.02, -0.2 * kDeg, 0, 0.1 * kDeg), lim);
  }
}

TEST_CASE("A blend to a far goal cruises at full speed once the stop is over",
          "[trajectory][blend]") {
  const MoveLimits lim;
  const std::shared_ptr<const Motion> m = makeMove(home(), at(0.05, 0, 0, 0, 0, 0), kPivot, lim);
  const auto b = checkBlend(m, m->duration() / 2, at(0.15, 0.02, 0, 0, 0, 0), lim);
  const auto late = sampledExtremes([&](double t) { return b->sample(t).pose; }, kPivot,
                                    b->duration() / 2, b->duration() / 2 + 1);
  CHECK(late.vt > 0.999 * lim.translation.velocity);
}

TEST_CASE("Blend with rotation-dominated and fast limits", "[trajectory][blend]") {
  // Fast rotation: the cross terms of composing two rotations matter.
  const MoveLimits lim{{0.01, 0.02, 0.2}, {0.05, 0.05, 0.5}};
  const std::shared_ptr<const Motion> m =
      makeMove(home(), at(0, 0, 0, 8 * kDeg, 0, 0), kPivot, lim);
  checkBlend(m, m->duration() / 2, at(0.01, 0, 0, 0, 6 * kDeg, 4 * kDeg), lim);
}

TEST_CASE("Blend from rest is an ordinary move; bad input is refused", "[trajectory][blend]") {
  const MoveLimits lim;
  const std::shared_ptr<const Motion> m = makeMove(home(), at(0.01, 0, 0, 0, 0, 0), kPivot, lim);
  const Pose goal = at(0, 0.01, 0, 0, 0, 0);
  const auto after = makeBlend(m, m->duration() + 1, goal, kPivot, lim);
  const auto plain = makeMove(m->goal(), goal, kPivot, lim);
  CHECK(after->duration() == Approx(plain->duration()));
  CHECK(poseError(after->sample(1.0).pose, plain->sample(1.0).pose) < 1e-15);
  CHECK_THROWS_AS(makeBlend(nullptr, 0, goal, kPivot, lim), std::invalid_argument);
  Pose bad = goal;
  bad.position.x() = NAN;
  CHECK_THROWS_AS(makeBlend(m, 0.5, bad, kPivot, lim), std::invalid_argument);
  CHECK_THROWS_AS(makeBlend(m, NAN, goal, kPivot, lim), std::invalid_argument);
  CHECK_THROWS_AS(makeBlend(m, 0.5, goal, kPivot, MoveLimits{{0, 1, 1}, {1, 1, 1}}),
                  std::invalid_argument);
}
