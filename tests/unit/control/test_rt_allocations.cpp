// The 1 kHz path allocates nothing (docs/architecture.md): encoder validation, forward
// kinematics tracking (general and similar, with and without the conditioning), the
// estimator's trust decision (valid, and each refusal, whose text changes only with its
// reason), the actuator command limiting and watchdog, the simulator's plant step and the
// planner's setpoint sampling. The control laws' update() is checked in test_controllers.cpp
// with the same counter (support/allocation_counter.cpp replaces operator new in this binary).
#include "../support/allocation_counter.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/io/actuator.hpp"
#include "hexapod/io/encoder.hpp"
#include "hexapod/kinematics/example_geometry.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/trajectory/move.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <new>
#include <vector>

using namespace hexapod;

namespace {

Pose home() {
  Pose p;
  p.position = examples::homePosition();
  return p;
}

/// 1 kHz steps of ~20 um / 10 urad away from a regular (non-singular) pose.
Pose servoPose(int k) {
  const double t = 1e-3 * k;
  Vector6d d;
  d << 0.02 * t, -0.01 * t, 0.005 * t, 0.03 + 0.005 * t, -0.025, 0.04 + 0.002 * t;
  return retract(home(), d);
}

const std::array<int, 6> kAllOk{};

}  // namespace

TEST_CASE("1 kHz path: encoder validation allocates nothing", "[alloc][io]") {
  io::EncoderLimits l;
  l.min_length_m = 1.2;
  l.max_length_m = 1.6;
  io::EncoderValidator v(l);
  io::EncoderSample s;
  s.length_m.fill(1.4);
  int bad = 0;
  const long made = test::allocationsDuring([&] {
    for (int k = 1; k <= 200; ++k) {
      s.sequence = static_cast<std::uint64_t>(k);
      for (int n = 0; n < 6; ++n)
        s.length_m[static_cast<std::size_t>(n)] = 1.4 + 1e-6 * k * (n + 1);
      if (k % 50 == 0) s.length_m[2] = NAN;  // the refusal path too
      if (!v.check(s).all_ok) ++bad;
    }
  });
  CHECK(made == 0);
  CHECK(bad >= 4);  // the NaN samples were judged bad (the check ran)
}

TEST_CASE("1 kHz path: forward kinematics tracking allocates nothing", "[alloc][fk]") {
  const auto gg = examples::generalSensors();
  const auto gs = examples::similarSensors();
  WorkspaceBox ws;
  ws.home = home();
  const GeneralForwardKinematics general(gg.legs, ws);
  const SimilarForwardKinematics similar(gs, ws);
  const ForwardKinematics dispatch(gg, ws);
  for (const bool condition : {false, true}) {
    Pose pg = servoPose(0), ps = servoPose(0), pd = servoPose(0);
    int ok = 0;
    const long made = test::allocationsDuring([&] {
      for (int k = 1; k <= 200; ++k) {
        const Pose truth = servoPose(k);
        const FkResult rg = general.track(legLengths(gg.legs, truth), pg, condition);
        const FkResult rs = similar.track(legLengths(gs.legs, truth), ps, condition);
        const FkResult rd = dispatch.solve(legLengths(gg.legs, truth), pd, condition);
        if (rg.ok() && rs.ok() && rd.ok()) {
          ++ok;
          pg = rg.pose();
          ps = rs.pose();
          pd = rd.pose();
        }
      }
    });
    CHECK(made == 0);
    CHECK(ok == 200);
    CHECK((pg.position - servoPose(200).position).norm() < 1e-9);
    CHECK((ps.position - servoPose(200).position).norm() < 1e-8);
  }
  // A refusal is allocation-free too (the error is a code, its text a constant).
  const long made = test::allocationsDuring([&] {
    const FkResult r = general.track(Vector6d::Constant(NAN), home());
    CHECK(r.error == FkError::NotFinite);
    const FkResult s = similar.track(Vector6d::Constant(10.0), home());
    CHECK_FALSE(s.ok());
  });
  CHECK(made == 0);
}

TEST_CASE("1 kHz path: the estimator's trust decision allocates nothing", "[alloc][estimator]") {
  for (const auto& g : {examples::generalSensors(), examples::similarSensors()}) {
    const bool similar = g.layout == SensorLayout::Similar;
    control::EstimatorParams p;
    p.sensors = g;
    p.workspace.home = home();
    p.sensor_noise = 5e-9;
    // The similar layout near home has cond ~1e5: a limit it meets, so the valid path runs.
    p.max_condition = similar ? 1e9 : 50;
    p.max_position_uncertainty = similar ? 0 : 1e-6;
    control::PoseEstimator e(p);
    e.estimate(legLengths(g.legs, servoPose(0)), kAllOk);  // the start-up (global) solve
    REQUIRE(e.hasPrior());
    int valid = 0, refused = 0;
    const long made = test::allocationsDuring([&] {
      for (int k = 1; k <= 300; ++k) {
        std::array<int, 6> status{};
        if (k % 100 == 0) status[3] = 2;  // a bad channel: a change of reason, and back
        const auto& r = e.estimate(legLengths(g.legs, servoPose(k)), status);
        r.valid ? ++valid : ++refused;
      }
      e.estimate(legLengths(g.legs, home()) * 3.0, kAllOk);  // FK fails: prior dropped
      e.estimate(legLengths(g.legs, servoPose(1)), kAllOk);  // so a global solve again
    });
    CHECK(made == 0);
    INFO(e.last().reason);
    CHECK(refused == 3);
    CHECK(valid == 297);
  }
}

TEST_CASE("1 kHz path: actuator limiting, the plant step and setpoint sampling allocate nothing",
          "[alloc][io][plant][trajectory]") {
  struct NullDriver final : io::ActuatorDriver {
    io::ActuatorDemand last;
    void write(const io::ActuatorDemand& d) override { last = d; }
    io::ActuatorStatus status() const override {
      io::ActuatorStatus s;
      s.valid = true;
      s.cycle = cycle;
      s.force_n = last.force_n;  // a healthy drive delivers its demand
      s.brake_engaged = last.brake;
      return s;
    }
    std::string name() const override { return "null"; }
    std::uint64_t cycle = 0;
  } driver;
  io::ActuatorOutput out(driver, io::ActuatorLimits{});

  plant::PlantParams pp = plant::example::params();
  plant::Plant sim(pp);
  const Vector6d hold = sim.holdingForces(pp.initial_pose);
  sim.setBrake(false);

  trajectory::MoveLimits limits;
  limits.translation = {0.02, 0.05, 0.5};
  limits.rotation = {5e-3, 1.25e-2, 0.125};
  const Pose goal = retract(pp.initial_pose, (Vector6d() << 0.01, 0, 0, 0, 0.001, 0).finished());
  const trajectory::PointToPointMove move(pp.initial_pose, goal, plant::example::pivot(), limits);

  double x = 0;
  io::ActuatorRequest hello;  // the controller's first command: BRAKE, disabled
  out.command(hello, 0.0);
  const long made = test::allocationsDuring([&] {
    for (int k = 1; k <= 100; ++k) {
      io::ActuatorRequest req;
      req.source_seq = static_cast<std::uint64_t>(k);
      req.mode = io::kModeForce;
      req.controller_state = io::kControllerEnabled;
      driver.cycle = req.source_seq;
      for (int n = 0; n < 6; ++n) req.force_n[static_cast<std::size_t>(n)] = hold(n);
      out.command(req, 1e-3 * k);
      sim.step(hold, 1e-3);
      const plant::SensorReading r = sim.readSensors();
      x += r.lengths(0) + move.sample(1e-3 * k).pose.position.x();
    }
    out.watchdog(10.0);  // the watchdog's brake path
  });
  CHECK(made == 0);
  CHECK(std::isfinite(x));
  CHECK(driver.last.brake);  // the watchdog braked
  CHECK(out.refused() == 0);
  CHECK(out.fault().code == io::ActuatorFaultCode::Stalled);  // the watchdog 9.9 s later
}

// The counter itself: a zero above means nothing only if every form of new is seen. The
// pointers are volatile so that the compiler may not elide a new/delete pair.
TEST_CASE("the allocation counter sees every form of operator new", "[control][rt][alloc]") {
  struct alignas(64) Wide {
    double v[8];
  };
  CHECK(test::allocationsDuring([] {
          int* volatile p = new int(1);
          delete p;
        }) == 1);
  CHECK(test::allocationsDuring([] {
          int* volatile p = new int[4];
          delete[] p;
        }) == 1);
  CHECK(test::allocationsDuring([] {
          int* volatile p = new (std::nothrow) int(2);
          delete p;
        }) == 1);
  CHECK(test::allocationsDuring([] {
          Wide* volatile p = new Wide();
          delete p;
        }) == 1);
  CHECK(test::allocationsDuring([] {
          Wide* volatile p = new Wide[3];
          delete[] p;
        }) == 1);
  CHECK(test::allocationsDuring([] { std::vector<double> v(100); }) == 1);
}
