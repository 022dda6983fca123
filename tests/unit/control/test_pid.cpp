// Pid6: proportional/integral/derivative action, anti-windup, derivative filter, input checks.
#include "hexapod/control/pid.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using hexapod::Vector6d;
using namespace hexapod::control;

namespace {

Pid6Params gains(double kp, double ki, double kd, double limit = 100.0) {
  Pid6Params p;
  p.kp.setConstant(kp);
  p.ki.setConstant(ki);
  p.kd.setConstant(kd);
  p.output_limit.setConstant(limit);
  p.integral_limit.setConstant(limit);
  p.derivative_time_constant = 0.0;
  return p;
}

const Vector6d kZero = Vector6d::Zero();

}  // namespace

TEST_CASE("Pid6 proportional and integral terms per channel", "[control][pid]") {
  Pid6 pid(gains(2.0, 10.0, 0.0));
  Vector6d desired;
  desired << 1, -1, 0.5, 0, 2, -2;
  pid.update(desired, kZero, kZero, 1e-3);
  for (int n = 0; n < 6; ++n)
    CHECK(pid.output()(n) == Approx(2.0 * desired(n) + 10.0 * desired(n) * 1e-3));
  for (int i = 1; i < 100; ++i) pid.update(desired, kZero, kZero, 1e-3);
  // After 0.1 s of constant error e: u = kp e + ki e 0.1
  for (int n = 0; n < 6; ++n) CHECK(pid.output()(n) == Approx(2.0 * desired(n) + 1.0 * desired(n)));
}

TEST_CASE("Pid6 derivative acts on the measurement: no kick on a setpoint step", "[control][pid]") {
  Pid6 pid(gains(0.0, 0.0, 5.0));
  pid.update(kZero, kZero, kZero, 1e-3);
  pid.update(Vector6d::Constant(1.0), kZero, kZero, 1e-3);  // setpoint step
  CHECK(pid.output().norm() == 0.0);
  pid.update(kZero, Vector6d::Constant(1e-3), kZero, 1e-3);  // measurement moves 1 m/s
  CHECK(pid.output()(0) == Approx(-5.0));
  // A desired rate equal to the measured rate cancels the damping.
  pid.update(kZero, Vector6d::Constant(2e-3), Vector6d::Constant(1.0), 1e-3);
  CHECK(std::abs(pid.output()(0)) < 1e-9);
}

TEST_CASE("Pid6 derivative filter is first order with the configured time constant",
          "[control][pid]") {
  Pid6Params p = gains(0.0, 0.0, 1.0, 1e9);
  p.derivative_time_constant = 0.01;
  Pid6 pid(p);
  pid.update(kZero, kZero, kZero, 1e-3);
  // Measurement ramps at 1 m/s: the filtered rate approaches 1 as 1 - (tau/(tau+dt))^k.
  const double a = 0.01 / (0.01 + 1e-3);
  for (int k = 1; k <= 50; ++k) {
    pid.update(kZero, Vector6d::Constant(k * 1e-3), kZero, 1e-3);
    CHECK(-pid.output()(3) == Approx(1.0 - std::pow(a, k)).epsilon(1e-9));
  }
  // A one-sample spike of one quantum is attenuated by dt / (tau + dt).
  Pid6 spike(p);
  spike.update(kZero, kZero, kZero, 1e-3);
  spike.update(kZero, Vector6d::Constant(5e-9), kZero, 1e-3);
  CHECK(std::abs(spike.output()(0)) == Approx(5e-6 * (1e-3 / 0.011)));
}

TEST_CASE("Pid6 anti-windup keeps the integrator bounded while saturated", "[control][pid]") {
  for (AntiWindup mode : {AntiWindup::Conditional, AntiWindup::BackCalculation}) {
    Pid6Params p = gains(1.0, 100.0, 0.0, 10.0);
    p.integral_limit.setConstant(1e6);  // only the anti-windup may hold it
    p.anti_windup = mode;
    p.tracking_time = 0.01;
    Pid6 pid(p);
    // A large error saturates the output for 2 s.
    for (int i = 0; i < 2000; ++i) pid.update(Vector6d::Constant(50.0), kZero, kZero, 1e-3);
    CHECK(pid.output()(0) == 10.0);
    CHECK(pid.state().saturated == 0x3f);
    CHECK(std::abs(pid.state().integral(0)) <= 10.0 + 1e-9);
    // When the error reverses, the output leaves the limit within a few steps (no wind-up
    // to unwind): one that had integrated 2 s of e = 50 would stay saturated for ~10 s.
    int steps = 0;
    while (pid.output()(0) >= 10.0 && steps < 10000) {
      pid.update(Vector6d::Constant(-1.0), kZero, kZero, 1e-3);
      ++steps;
    }
    CHECK(steps < 200);
  }
}

TEST_CASE("Pid6 integral clamp and freeze", "[control][pid]") {
  Pid6Params p = gains(0.0, 1000.0, 0.0, 100.0);
  p.integral_limit.setConstant(3.0);
  Pid6 pid(p);
  for (int i = 0; i < 100; ++i) pid.update(Vector6d::Constant(1.0), kZero, kZero, 1e-3);
  CHECK(pid.output()(0) == Approx(3.0));
  const double before = pid.state().integral(1);
  pid.update(Vector6d::Constant(-1.0), kZero, kZero, 1e-3, /*freeze_integrator=*/true);
  CHECK(pid.state().integral(1) == before);
}

TEST_CASE("Pid6 rejects non-finite input, leaving its state untouched; clamps dt",
          "[control][pid]") {
  Pid6 pid(gains(1.0, 1.0, 1.0));
  pid.update(Vector6d::Constant(1.0), kZero, kZero, 1e-3);
  const Pid6State before = pid.state();
  Vector6d bad = kZero;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(pid.update(kZero, bad, kZero, 1e-3));
  CHECK_FALSE(pid.update(kZero, kZero, kZero, std::numeric_limits<double>::infinity()));
  CHECK(pid.state().integral == before.integral);
  CHECK(pid.output() == before.output);
  // dt = 10 s is clamped to dt_max (5 ms): the integral grows by ki e dt_max at most.
  Pid6 big(gains(0.0, 1.0, 0.0));
  big.update(Vector6d::Constant(1.0), kZero, kZero, 10.0);
  CHECK(big.state().integral(0) == Approx(5e-3));
  Pid6 neg(gains(0.0, 1.0, 0.0));
  neg.update(Vector6d::Constant(1.0), kZero, kZero, -1.0);
  CHECK(neg.state().integral(0) == Approx(1e-4));
}

TEST_CASE("Pid6Params validation names the field", "[control][pid]") {
  Pid6Params p = gains(1, 1, 1);
  p.kp(3) = -1;
  CHECK_THROWS_WITH(Pid6(p), Catch::Contains("kp"));
  p = gains(1, 1, 1);
  p.output_limit(0) = 0;
  CHECK_THROWS_WITH(Pid6(p), Catch::Contains("output_limit"));
  p = gains(1, 1, 1);
  p.dt_min = 0;
  CHECK_THROWS_WITH(Pid6(p), Catch::Contains("dt_min"));
}

TEST_CASE("pidFromBandwidth places a double PI zero", "[control][pid]") {
  const Pid6Params p = pidFromBandwidth(100.0, 20.0, 10.0);
  CHECK(p.kd(0) == 100.0);
  CHECK(p.kp(3) == 4000.0);
  CHECK(p.ki(5) == 40000.0);
  CHECK(p.integral_limit(0) == 5.0);
  CHECK_THROWS_AS(pidFromBandwidth(-1.0, 20.0, 10.0), std::invalid_argument);
}
