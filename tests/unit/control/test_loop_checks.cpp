// The loop-sample checks (issue 13): every Setpoint and PlatformState at the controller and
// every SensorLengths at the estimator is judged before use; a bad one is refused with the
// field and the value, counted, and does not become the reference of the next.
#include "hexapod/control/loop_checks.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

using namespace hexapod;
using namespace hexapod::control;

namespace {

constexpr std::int64_t kMs = 1'000'000;

PoseEnvelope envelope() {
  PoseEnvelope e;
  e.workspace.home = plant::example::home();
  e.workspace.translation_half_range = Eigen::Vector3d::Constant(0.2);
  e.workspace.max_rotation = 0.1745;
  e.pivot_lever = 0.5;
  return e;
}

Vector6d homeLengths() { return legLengths(plant::example::sensors(), plant::example::home()); }

SetpointLimits setpointLimits() {
  SetpointLimits l;
  l.min_length = homeLengths().minCoeff() - 0.3;
  l.max_length = homeLengths().maxCoeff() + 0.3;
  l.envelope = envelope();
  return l;
}

StateLimits stateLimits() {
  StateLimits l;
  l.min_length = homeLengths().minCoeff() - 0.3;
  l.max_length = homeLengths().maxCoeff() + 0.3;
  l.envelope = envelope();
  return l;
}

SetpointSample setpointAt(const Pose& p, std::uint64_t seq, std::int64_t t_ns) {
  SetpointSample s;
  s.meta = {seq, 7, t_ns};
  s.enable = true;
  s.position = p.position;
  s.quaternion = Eigen::Vector4d(p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z());
  s.lengths = legLengths(plant::example::sensors(), p);
  return s;
}

StateSample stateAt(const Pose& p, std::uint64_t seq, std::int64_t t_ns) {
  StateSample s;
  s.meta = {seq, 9, t_ns};
  s.valid = true;
  s.position = p.position;
  s.quaternion = Eigen::Vector4d(p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z());
  s.lengths = legLengths(plant::example::sensors(), p);
  return s;
}

Pose shifted(double dx) {
  return retract(plant::example::home(), (Vector6d() << dx, 0, 0, 0, 0, 0).finished());
}

std::string text(const Verdict& v) {
  char b[120];
  describe(v, b, sizeof b);
  return b;
}

}  // namespace

TEST_CASE("setpoint check: the planner's own moving stream passes", "[control][checks]") {
  SetpointChecker c(plant::example::sensors(), setpointLimits());
  // 20 mm/s along x (the planner's hard translation limit), ramped at 0.05 m/s^2.
  double x = 0, v = 0;
  for (int k = 0; k < 2000; ++k) {
    v = std::min(0.02, v + 0.05e-3);
    x += v * 1e-3;
    SetpointSample s = setpointAt(shifted(x), 0, k * kMs);
    s.rates = lengthJacobian(plant::example::sensors(), shifted(x)) *
              (Vector6d() << v, 0, 0, 0, 0, 0).finished();
    REQUIRE(c.check(s).ok());
  }
  CHECK(c.accepted() == 2000);
  CHECK(c.refused() == 0);
}

TEST_CASE("setpoint check: garbage is refused naming the field, the last good one stays",
          "[control][checks]") {
  SetpointChecker c(plant::example::sensors(), setpointLimits());
  const SetpointSample good = setpointAt(plant::example::home(), 0, 0);
  REQUIRE(c.check(good).ok());
  std::int64_t t = 0;
  auto next = [&](SetpointSample s) {
    t += kMs / 10;  // within the planner's 5 ms: its stream is alive
    s.meta.arrival_ns = t;
    return c.check(s);
  };
  SetpointSample s = good;
  s.lengths(2) = NAN;
  CHECK(next(s).fault == SampleFault::NotFinite);
  s = good;
  s.rates(4) = std::numeric_limits<double>::infinity();
  CHECK(next(s).fault == SampleFault::NotFinite);
  s = good;
  s.lengths(1) = 10;
  const Verdict len = next(s);
  CHECK(len.fault == SampleFault::Length);
  CHECK(len.channel == 1);
  CHECK(text(len).find("length of sensor 2 10 m") == 0);
  s = setpointAt(shifted(0.5), 0, 0);  // a pose outside the workspace, its own lengths
  CHECK(next(s).fault != SampleFault::None);
  s = good;
  s.quaternion *= 1.01;
  CHECK(next(s).fault == SampleFault::Quaternion);
  s = good;
  s.position.x() += 1e-4;  // lengths of another pose
  CHECK(next(s).fault == SampleFault::Inconsistent);
  s = good;
  s.rates(3) = 0.06;  // beyond 0.05 m/s
  const Verdict rate = next(s);
  CHECK(rate.fault == SampleFault::Rate);
  CHECK(text(rate) == "rate of sensor 4 0.06 m/s (limit 0.05)");
  // A step of 1 mm in one period: 1 m/s, beyond the rate limit.
  s = setpointAt(shifted(1e-3), 0, 0);
  CHECK(next(s).fault == SampleFault::Jump);
  // A rate step of 1 mm/s in one period: 1 m/s^2, beyond 0.25.
  s = good;
  s.rates.setConstant(1e-3);
  s.rates(0) = 0;
  const Verdict acc = next(s);
  CHECK(acc.fault == SampleFault::Acceleration);
  CHECK(acc.value == Approx(1.0).epsilon(0.02));
  // From a second writer while the planner is alive.
  s = good;
  s.meta.writer = 99;
  CHECK(next(s).fault == SampleFault::OtherWriter);
  CHECK(c.refused() == 10);
  CHECK(c.accepted() == 1);
  // The reference is still the good one: a small step from it passes.
  CHECK(next(setpointAt(shifted(1e-5), 0, 0)).ok());
}

TEST_CASE("setpoint check: sequence order, a disabled stream and a restarted planner",
          "[control][checks]") {
  SetpointChecker c(plant::example::sensors(), setpointLimits());
  REQUIRE(c.check(setpointAt(plant::example::home(), 100, 0)).ok());
  CHECK(c.check(setpointAt(plant::example::home(), 100, kMs)).ok());  // repeats are allowed
  CHECK(c.check(setpointAt(plant::example::home(), 99, 2 * kMs)).fault == SampleFault::OutOfOrder);
  CHECK(c.check(setpointAt(plant::example::home(), 100 + 5000, 3 * kMs)).fault ==
        SampleFault::TooFarAhead);
  // Disabled, the planner follows the estimate: a jump is no fault.
  SetpointSample off = setpointAt(shifted(2e-3), 101, 4 * kMs);
  off.enable = false;
  CHECK(c.check(off).ok());
  // ENABLE starts where it is: the first enabled setpoint is not judged against a disabled one.
  CHECK(c.check(setpointAt(plant::example::home(), 102, 5 * kMs)).ok());
  // A new writer with an old sequence after the stream was silent for its timeout (5 ms).
  SetpointSample restarted = setpointAt(plant::example::home(), 3, 11 * kMs);
  restarted.meta.writer = 8;
  CHECK(c.check(restarted).ok());
}

TEST_CASE("state check: garbage, duplicates, resends and a second writer", "[control][checks]") {
  StateChecker c(plant::example::sensors(), stateLimits());
  const StateSample good = stateAt(plant::example::home(), 10, 0);
  REQUIRE(c.check(good) == StateUse::Apply);
  StateSample s = good;
  s.meta.arrival_ns = kMs;
  CHECK(c.check(s) == StateUse::Resend);  // the same step again (lockstep re-send)
  s.lengths(0) += 1e-6;
  CHECK(c.check(s) == StateUse::Refused);  // the same sequence with other lengths
  CHECK(c.lastRefusal().fault == SampleFault::Duplicate);
  s = stateAt(plant::example::home(), 9, 2 * kMs);
  CHECK(c.check(s) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::OutOfOrder);
  s = stateAt(plant::example::home(), 11, 2 * kMs);
  s.quaternion = Eigen::Vector4d(0.5, 0.5, 0.5, 0.6);
  CHECK(c.check(s) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::Quaternion);
  s = stateAt(plant::example::home(), 11, 2 * kMs);
  s.position.z() = NAN;
  CHECK(c.check(s) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::NotFinite);
  s = stateAt(shifted(1e-3), 11, 2 * kMs);  // 1 mm in one sample: 1 m/s
  CHECK(c.check(s) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::Jump);
  s = stateAt(plant::example::home(), 11, 2 * kMs);
  s.meta.writer = 1234;
  CHECK(c.check(s) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::OtherWriter);
  // An invalid estimate is only sequence-checked: the law refuses it itself.
  s = stateAt(plant::example::home(), 11, 2 * kMs);
  s.valid = false;
  s.position.setConstant(NAN);
  CHECK(c.check(s) == StateUse::Apply);
  CHECK(c.check(stateAt(shifted(1e-5), 12, 3 * kMs)) == StateUse::Apply);
  CHECK(c.refused() == 6);
}

TEST_CASE("state check: 1000 random samples from a second participant are all refused",
          "[control][checks][fuzz]") {
  StateChecker c(plant::example::sensors(), stateLimits());
  SetpointChecker sc(plant::example::sensors(), setpointLimits());
  REQUIRE(c.check(stateAt(plant::example::home(), 1, 0)) == StateUse::Apply);
  REQUIRE(sc.check(setpointAt(plant::example::home(), 1, 0)).ok());
  std::mt19937_64 rng(13);
  auto garbage = [&](int k) {
    double d;
    switch (k % 5) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return 1e300;
      case 3: {
        const std::uint64_t bits = rng();
        std::memcpy(&d, &bits, sizeof d);
        return d;
      }
      default:
        return std::uniform_real_distribution<double>(-2, 2)(rng);
    }
  };
  int applied = 0;
  for (int k = 0; k < 1000; ++k) {
    StateSample s;
    s.meta = {k % 2 ? 1 + rng() % 3000 : rng(), k % 3 ? 9u : 77u, (k + 1) * 100'000};
    s.valid = true;
    for (int i = 0; i < 3; ++i) s.position(i) = garbage(k + i);
    for (int i = 0; i < 4; ++i) s.quaternion(i) = garbage(k + 3 + i);
    for (int n = 0; n < 6; ++n) s.lengths(n) = garbage(k + n);
    if (c.check(s) != StateUse::Refused) ++applied;
    SetpointSample p;
    p.meta = {s.meta.seq, s.meta.writer, s.meta.arrival_ns};
    p.enable = k % 2;
    p.position = s.position;
    p.quaternion = s.quaternion;
    p.lengths = s.lengths;
    for (int n = 0; n < 6; ++n) p.rates(n) = garbage(k + 2 * n);
    if (sc.check(p).ok()) ++applied;
  }
  CHECK(applied == 0);
  CHECK(c.refused() == 1000);
  CHECK(sc.refused() == 1000);
}

TEST_CASE("sensor-length check: OK channels finite and in range, in sequence",
          "[control][checks]") {
  LengthLimits l;
  l.min_length = 1.0;
  l.max_length = 1.7;
  LengthChecker c(l);
  LengthSample s;
  s.meta = {5, 1, 0};
  s.lengths.setConstant(1.3);
  s.ok_mask = 0x3f;
  REQUIRE(c.check(s) == StateUse::Apply);
  CHECK(c.check(s) == StateUse::Apply);  // a re-send: solved again, the same pose
  LengthSample b = s;
  b.lengths(3) = 1.31;
  CHECK(c.check(b) == StateUse::Refused);  // the same sequence, other lengths
  b = s;
  b.meta.seq = 6;
  b.lengths(2) = NAN;
  CHECK(c.check(b) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::NotFinite);
  b.ok_mask = 0x3f & ~(1u << 2);  // the encoder flagged it: the estimator's status check
  CHECK(c.check(b) == StateUse::Apply);
  b.meta.seq = 7;
  b.lengths(2) = 1.3;
  b.lengths(5) = 2.5;
  CHECK(c.check(b) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::Length);
  CHECK(c.lastRefusal().channel == 5);
  b = s;
  b.meta.seq = 4;
  CHECK(c.check(b) == StateUse::Refused);
  CHECK(c.lastRefusal().fault == SampleFault::OutOfOrder);
  CHECK(c.refused() == 4);
}

TEST_CASE("loop checks: bad limits name the field", "[control][checks]") {
  SetpointLimits l = setpointLimits();
  l.max_rate = 0;
  CHECK_THROWS_WITH(SetpointChecker(plant::example::sensors(), l), Catch::Contains("max_rate"));
  StateLimits s = stateLimits();
  s.min_length = s.max_length;
  CHECK_THROWS_WITH(StateChecker(plant::example::sensors(), s), Catch::Contains("min_length"));
}
