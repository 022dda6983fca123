// Motions: the straight-line move as a Motion, the scalar stop and the controlled stop.
// Limits are checked on finite differences of the sampled poses (motion_check.hpp), not on
// what the motion reports about itself.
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
// Rounding in third differences of positions near 1 m at 1 kHz: ~1e-6 m/s^3, i.e. 2e-5 of
// the jerk limit.
constexpr double kTol = 1e-4;
const Eigen::Vector3d kPivot(0, 0, 0.5);

Pose startPose() {
  Pose p;
  p.position = Eigen::Vector3d(0.01, -0.02, 1.0);
  p.rotation = fromFixedXYZ({0.001, -0.002, 0.003});
  return p;
}

// The check: 50 mm and 0.5 deg, about an oblique axis.
Pose goalPose() {
  return poseFromPivotMotion(startPose(), kPivot, Eigen::Vector3d(0.03, -0.04, 0.0),
                             fromFixedXYZ({0.3 * kDeg, -0.4 * kDeg, 0.0}));
}

void checkScalarStop(double v0, double a0, const Limits& l) {
  const ScalarStop s(v0, a0, l);
  const double T = s.duration();
  const double h = T / 20000;
  ScalarSample prev = s.sample(0);
  CHECK(prev.velocity == v0);
  CHECK(prev.acceleration == a0);
  const double a_bound = std::max(l.acceleration, std::abs(a0));
  for (int i = 1; i <= 20000; ++i) {
    const ScalarSample x = s.sample(i * h);
    CHECK(std::abs(x.jerk) <= l.jerk * (1 + 1e-12));
    CHECK(std::abs(x.acceleration) <= a_bound * (1 + 1e-9));
    // Continuous: velocity and acceleration change by no more than the bounds allow.
    CHECK(std::abs(x.acceleration - prev.acceleration) <= l.jerk * h * (1 + 1e-6));
    CHECK(std::abs(x.velocity - prev.velocity) <= a_bound * h * (1 + 1e-6));
    CHECK(std::abs((x.position - prev.position) / h - 0.5 * (x.velocity + prev.velocity)) <=
          1e-9 + l.jerk * h * h);
    prev = x;
  }
  const ScalarSample end = s.sample(T);
  CHECK(end.velocity == 0);
  CHECK(end.acceleration == 0);
  CHECK(end.position == s.distance());
  CHECK(std::abs(prev.velocity) < 1e-15);
  CHECK(s.sample(T + 1).position == s.distance());
}

}  // namespace

TEST_CASE("ScalarStop brings any state to rest within the jerk limit", "[trajectory][stop]") {
  const Limits l{0.005, 0.01, 0.05};
  SECTION("cruising: constant deceleration, minimum time") {
    checkScalarStop(0.005, 0, l);
    const ScalarStop s(0.005, 0, l);
    CHECK(s.duration() == Approx(0.005 / 0.01 + 0.01 / 0.05));
    CHECK(s.distance() == Approx(0.005 * s.duration() / 2));
  }
  SECTION("slow: the acceleration limit is not reached") { checkScalarStop(1e-4, 0, l); }
  SECTION("still accelerating") { checkScalarStop(0.003, 0.008, l); }
  SECTION("already decelerating") { checkScalarStop(0.003, -0.006, l); }
  SECTION("decelerating hard at low speed: comes back a little") {
    checkScalarStop(1e-4, -0.009, l);
    CHECK(ScalarStop(1e-4, -0.009, l).distance() < ScalarStop(1e-4, 0, l).distance());
  }
  SECTION("over the acceleration limit") {
    checkScalarStop(0.004, 0.02, l);
    checkScalarStop(0.004, -0.03, l);
  }
  SECTION("moving backwards") {
    checkScalarStop(-0.004, 0.002, l);
    CHECK(ScalarStop(-0.004, 0, l).distance() == Approx(-ScalarStop(0.004, 0, l).distance()));
  }
  SECTION("from acceleration alone") { checkScalarStop(0, 0.01, l); }
  SECTION("at rest") {
    const ScalarStop s(0, 0, l);
    CHECK(s.duration() == 0);
    CHECK(s.distance() == 0);
  }
  CHECK_THROWS_AS(ScalarStop(NAN, 0, l), std::invalid_argument);
  CHECK_THROWS_AS(ScalarStop(0, 0, Limits{1, 0, 1}), std::invalid_argument);
}

TEST_CASE(
    "Straight-line move of 50 mm / 0.5 deg: on the line, one rotation axis, within the limits",
    "[trajectory][move]") {
  const MoveLimits lim;
  const auto m = makeMove(startPose(), goalPose(), kPivot, lim);
  const Eigen::Vector3d c0 = startPose().toBase(kPivot), c1 = goalPose().toBase(kPivot);
  const Eigen::Vector3d dir = (c1 - c0).normalized();
  CHECK((c1 - c0).norm() == Approx(0.05));
  const Eigen::Vector3d axis = difference(goalPose(), startPose()).tail<3>();
  CHECK(axis.norm() == Approx(0.5 * kDeg));
  double line_dev = 0, axis_dev = 0;
  for (double t = 0; t <= m->duration(); t += 1e-3) {
    const PoseSample s = m->sample(t);
    const Eigen::Vector3d c = s.pose.toBase(kPivot) - c0;
    line_dev = std::max(line_dev, (c - c.dot(dir) * dir).norm());
    const Eigen::Vector3d r = difference(s.pose, startPose()).tail<3>();
    axis_dev = std::max(axis_dev, r.cross(axis.normalized()).norm());
  }
  CHECK(line_dev < 1e-12);
  CHECK(axis_dev < 1e-12);
  const auto e = sampledExtremes(*m, kPivot);
  CHECK(excess(e, lim) < kTol);
  // The binding (translation) limits are reached: the check above is not vacuous.
  CHECK(e.vt > 0.999 * lim.translation.velocity);
  CHECK(e.at > 0.99 * lim.translation.acceleration);
  CHECK(e.jt > 0.99 * lim.translation.jerk);
  CHECK(poseError(m->sample(m->duration()).pose, goalPose().canonical()) == 0);
  CHECK(m->sample(m->duration() + 5).done);
  CHECK(poseError(m->goal(), goalPose().canonical()) == 0);
  CHECK_THROWS_AS(makeMove(startPose(), goalPose(), kPivot, MoveLimits{{0, 1, 1}, {1, 1, 1}}),
                  std::invalid_argument);
}

namespace {

// Stops the move at t_stop and checks: continuous with the move at the switch, within the
// limits across it, at rest at the end, and still on the move's straight line.
void checkStopDuringMove(double t_stop) {
  const MoveLimits lim;
  const auto m = makeMove(startPose(), goalPose(), kPivot, lim);
  const PoseSample now = m->sample(t_stop);
  const auto stop = makeStop(now, kPivot, lim);
  const PoseSample s0 = stop->sample(0);
  CHECK(poseError(s0.pose, now.pose) < 1e-15);
  CHECK((s0.velocity - now.velocity).norm() < 1e-15);
  CHECK((s0.acceleration - now.acceleration).norm() < 1e-15);
  auto joined = [&](double t) { return t < 0 ? m->sample(t_stop + t).pose : stop->sample(t).pose; };
  const auto e = sampledExtremes(joined, kPivot, -0.05, stop->duration() + 0.01);
  CHECK(excess(e, lim) < kTol);
  // At rest: the last samples do not move.
  const auto tail = sampledExtremes(joined, kPivot, stop->duration(), stop->duration() + 0.01);
  CHECK(tail.vt == 0);
  CHECK(tail.vr == 0);
  CHECK(stop->sample(stop->duration()).done);
  CHECK(poseError(stop->sample(stop->duration()).pose, stop->goal()) == 0);
  // It stops short of the goal and on the line, turning about the same axis.
  const Eigen::Vector3d c0 = startPose().toBase(kPivot), c1 = goalPose().toBase(kPivot);
  const Eigen::Vector3d dir = (c1 - c0).normalized();
  const Eigen::Vector3d axis = difference(goalPose(), startPose()).tail<3>().normalized();
  for (double t = 0; t <= stop->duration(); t += 0.01) {
    const Pose p = stop->sample(t).pose;
    const Eigen::Vector3d c = p.toBase(kPivot) - c0;
    CHECK((c - c.dot(dir) * dir).norm() < 1e-12);
    CHECK(difference(p, startPose()).tail<3>().cross(axis).norm() < 1e-12);
  }
  const double travelled = (stop->goal().toBase(kPivot) - c0).dot(dir);
  CHECK(travelled >= (now.pose.toBase(kPivot) - c0).dot(dir));
  CHECK(travelled <= 0.05 + 1e-12);
}

}  // namespace

TEST_CASE("Controlled stop during a move: continuous, within the limits, on the line, at rest",
          "[trajectory][stop]") {
  const auto m = makeMove(startPose(), goalPose(), kPivot, MoveLimits{});
  SECTION("accelerating (jerk up)") { checkStopDuringMove(0.1); }
  SECTION("accelerating (jerk down)") { checkStopDuringMove(0.6); }
  SECTION("cruising") { checkStopDuringMove(m->duration() / 2); }
  SECTION("decelerating") { checkStopDuringMove(m->duration() - 0.3); }
  SECTION("at the start: nothing to do") {
    const auto stop = makeStop(m->sample(0), kPivot, MoveLimits{});
    CHECK(stop->duration() == 0);
    CHECK(poseError(stop->goal(), startPose()) < 1e-15);
  }
}

TEST_CASE(
    "Controlled stop with sideways acceleration (tracking, blends): continuous and within limits",
    "[trajectory][stop]") {
  const MoveLimits lim;
  PoseSample now;
  now.pose = startPose();
  // Pivot velocity along x, acceleration mostly along y; angular velocity about z,
  // angular acceleration about x: a curved path.
  const Eigen::Vector3d rp = now.pose.rotation * kPivot;
  const Eigen::Vector3d w(0, 0, 0.002), dw(0.004, 0, 0);
  const Eigen::Vector3d dc(0.003, 0, 0), ddc(0.001, 0.005, 0);
  now.velocity << dc - w.cross(rp), w;
  now.acceleration << ddc - dw.cross(rp) - w.cross(w.cross(rp)), dw;
  const auto stop = makeStop(now, kPivot, lim);
  const PoseSample s0 = stop->sample(0);
  CHECK((s0.velocity - now.velocity).norm() < 1e-15);
  CHECK((s0.acceleration - now.acceleration).norm() < 1e-15);
  // Joined to the state's own constant-jerk-free continuation before the switch.
  auto before = [&](double t) {
    Pose p;
    const Eigen::Vector3d phi = w * t + 0.5 * dw * t * t;
    p.rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized())) * now.pose.rotation;
    p.position = now.pose.toBase(kPivot) + dc * t + 0.5 * ddc * t * t - p.rotation * kPivot;
    return p;
  };
  auto joined = [&](double t) { return t < 0 ? before(t) : stop->sample(t).pose; };
  const auto e = sampledExtremes(joined, kPivot, 0.0, stop->duration() + 0.01);
  INFO("excess " << excess(e, lim));
  CHECK(excess(e, lim) < kTol);
  const auto e_switch = sampledExtremes(joined, kPivot, -0.01, 0.01);
  CHECK(e_switch.at < lim.translation.acceleration * 1.001);
  CHECK(e_switch.ar < lim.rotation.acceleration * 1.001);
  const auto tail = sampledExtremes(joined, kPivot, stop->duration(), stop->duration() + 0.01);
  CHECK(tail.vt == 0);
  CHECK(tail.vr == 0);
  // The reported velocity agrees with the poses (the pivot-to-origin conversion is right).
  const double t = stop->duration() / 3, h = 1e-6;
  const Vector6d fd = difference(stop->sample(t + h).pose, stop->sample(t - h).pose) / (2 * h);
  CHECK((fd - stop->sample(t).velocity).norm() < 1e-8);
  CHECK_THROWS_AS(makeStop(now, Eigen::Vector3d(NAN, 0, 0), lim), std::invalid_argument);
}
