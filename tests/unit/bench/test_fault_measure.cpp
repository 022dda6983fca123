// hexapod-bench faults' measurement (tools/hexapod-bench/faults/measure.hpp) on made-up
// series: where injection and safe command are, what detect_ms, excursion and held come to.
#include "hexapod/plant/brake_bound.hpp"
#include "hexapod/plant/example.hpp"
#include "measure.hpp"

#include <catch2/catch.hpp>

#include <limits>

namespace hexapod::bench::faults {

namespace {

// A platform following its plan along x at 1 um per step, a fault on sensor channel 3 from
// step `fault`, the amplifiers braked from step `brake` (none: 0) on, the platform stopping
// there and then creeping `creep_m` per step.
Series series(std::uint64_t fault, std::uint64_t brake, double creep_m = 0,
              std::uint64_t release = 0) {
  Series s;
  double x_at_brake = 0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    PoseRec plan;
    plan.seq = k;
    plan.recv_ns = k * 1'000'000;
    plan.position.x() = static_cast<double>(k) * 1e-6;
    s.setpoint.push_back(plan);
    PoseRec t = plan;
    const bool braked = brake != 0 && k >= brake && (release == 0 || k < release);
    if (brake != 0 && k == brake) x_at_brake = plan.position.x();
    if (braked) t.position.x() = x_at_brake + creep_m * static_cast<double>(k - brake);
    if (k >= fault) t.sensor_fault = 1u << 2;
    s.truth.push_back(t);
    s.status.push_back(BrakeRec{k, plan.recv_ns, braked, {}});
  }
  return s;
}

Injection lockstep() {
  Injection inj;
  inj.lockstep = true;
  inj.sensor_mask = 1u << 2;
  return inj;
}

}  // namespace

TEST_CASE("fault measurement: lockstep detection, excursion and hold", "[bench]") {
  SECTION("braked 3 steps after the fault, still for 1 s") {
    const Figures f = measure(series(1000, 1003), lockstep());
    CHECK(f.injected);
    CHECK(f.detected);
    CHECK(f.inject_seq == 1000);
    CHECK(f.safe_seq == 1003);
    CHECK(f.detect_ms == Approx(3.0));
    CHECK(f.excursion_um == Approx(0).margin(1e-9));
    CHECK(f.held);
  }
  SECTION("creeping 20 nm per step while braked: 20 um over the hold, not held") {
    const Figures f = measure(series(1000, 1003, 20e-9), lockstep());
    CHECK(f.detected);
    CHECK(f.excursion_um == Approx(20.0).epsilon(0.01));
    CHECK_FALSE(f.held);
    CHECK(f.why.find("while braked") != std::string::npos);
  }
  SECTION("brakes let go 200 ms later: not held, the excursion window ends there") {
    const Figures f = measure(series(1000, 1003, 0, 1203), lockstep());
    CHECK(f.detected);
    CHECK_FALSE(f.held);
    CHECK(f.why.find("released 200 ms") != std::string::npos);
    CHECK(f.excursion_um == Approx(0).margin(1e-9));
  }
  SECTION("a 3-step brake blip before the real brake is not the detection") {
    Series s = series(1000, 1050);
    for (auto& b : s.status)
      if (b.seq >= 1010 && b.seq < 1013) b.brake = true;  // a watchdog blip on a host stall
    const Figures f = measure(s, lockstep());
    CHECK(f.detected);
    CHECK(f.safe_seq == 1050);
    CHECK(f.detect_ms == Approx(50.0));
    CHECK(f.why.find("3 brake samples shorter than 10 ms ignored") != std::string::npos);
  }
  SECTION("never braked: not detected, measured against the plan") {
    Series s = series(1000, 0);
    for (auto& t : s.truth)
      if (t.seq >= 1000) t.position.x() += 5e-6;  // a 5 um error the loop followed
    const Figures f = measure(s, lockstep());
    CHECK(f.injected);
    CHECK_FALSE(f.detected);
    CHECK_FALSE(f.held);
    CHECK(f.excursion_um == Approx(5.0));
  }
  SECTION("the fault never showed in the truth") {
    Injection inj = lockstep();
    inj.sensor_mask = 1u << 4;
    const Figures f = measure(series(1000, 1003), inj);
    CHECK_FALSE(f.injected);
    CHECK_FALSE(f.detected);
  }
}

TEST_CASE("fault measurement: real time, the drive's brake when the simulator is gone", "[bench]") {
  Series s = series(1000, 1003);
  s.status.clear();  // the simulator was killed: only actuator_io's drive is left
  for (std::uint64_t k = 0; k < 3000; ++k)
    s.drive.push_back(BrakeRec{k, k * 1'000'000 + 500'000, k >= 1002, {}});
  Injection inj;
  inj.lockstep = false;
  inj.t_ns = 1000 * 1'000'000;
  const Figures f = measure(s, inj);
  CHECK(f.detected);
  CHECK(f.safe_seq == 1003);  // the drive answering step 1002 takes effect in step 1003
  CHECK(f.detect_ms == Approx(2.5));
  CHECK(f.held);
}

TEST_CASE("fault measurement: an actuator fault against the model's bound", "[bench]") {
  plant::PlantParams p = plant::example::params();
  // The platform at home moving 1 um per step along x, the drive of channel 3 (index 2) at
  // 9600 N until the fault at step 1000, braked from step 1001; the plan 2 um ahead.
  Series s = series(1000, 1001);
  for (auto* v : {&s.truth, &s.setpoint})
    for (auto& r : *v) r.position += p.initial_pose.position;
  for (auto& r : s.setpoint) r.position.x() += 2e-6;
  for (auto& r : s.truth) r.actuator_fault = r.sensor_fault;
  for (auto& b : s.status) b.force_n[2] = b.seq < 1000 ? 9600 : 0;
  Injection inj;
  inj.actuator_mask = 1u << 2;
  const double none = std::numeric_limits<double>::infinity();
  const Figures f = measure(s, inj, 1.0, none, none);
  REQUIRE(f.detected);
  const ActuatorBound b = actuatorBound(s, f, p, plant::ActuatorFault::Dead, 0, 2, 1e-3);
  REQUIRE(b.ok);
  CHECK(b.force_n == 9600);
  CHECK(b.change_n == Approx(-9600));
  CHECK(b.fault_ms == Approx(1.0));
  Pose at;
  at.position = s.truth[999].position;
  const plant::BrakeBound m = plant::brakeBound(
      p.actuator, p.actuators, at, 2, -9600, (Vector6d() << 1e-3, 0, 0, 0, 0, 0).finished(), 1e-3);
  CHECK(b.model_um == Approx(1e6 * m.translation_m));
  CHECK(b.model_urad == Approx(1e6 * m.rotation_rad));
  CHECK(b.offset_um == Approx(3.0).margin(1e-6));  // the plan 2 um ahead, one step on
  CHECK(b.bound_um == Approx(b.model_um + b.offset_um));
  // Without the status before the fault there is no force to bound.
  s.status.erase(s.status.begin() + 999);
  const ActuatorBound missing = actuatorBound(s, f, p, plant::ActuatorFault::Dead, 0, 2, 1e-3);
  CHECK_FALSE(missing.ok);
  CHECK(missing.why.find("missing") != std::string::npos);
}

}  // namespace hexapod::bench::faults
