// The controller evaluates the setpoint at the state's sample. In lockstep the planner and the
// estimator answer the same sensor sample in parallel, so the setpoint of sample k arrives
// before or after the state of k as that race goes; used as it was, the law's error stepped by
// one period of the setpoint's motion each time the race flipped (50-110 N of force chatter in
// the integration tests, the sensor cross-check's noise floor: docs/faults.md).
#include "loop_fixture.hpp"

#include <cmath>

using namespace hexapod;
using hexapod::test::Loop;

namespace {

constexpr double kPeriod = 1e-3;
constexpr double kSpeed = 2e-3;  // m/s along x: a fast slew, well within the planner's limits

Pose poseAt(int k) {
  return retract(plant::example::home(),
                 (Vector6d() << kSpeed * k * kPeriod, 0, 0, 0, 0, 0).finished());
}

msg::PlatformState stateAt(int k) {
  msg::PlatformState s;
  const Pose p = poseAt(k);
  s.header().source_seq(static_cast<std::uint64_t>(k));
  s.valid(true);
  s.pose().position_m({p.position.x(), p.position.y(), p.position.z()});
  s.pose().quaternion({p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()});
  const Vector6d L = legLengths(plant::example::sensors(), p);
  for (int n = 0; n < 6; ++n) s.sensor_lengths_m()[n] = L(n);
  return s;
}

// `seq`: false for a setpoint without a sample behind it (the real-time planner's).
msg::Setpoint setpointAt(int k, bool seq, bool enable = true) {
  msg::Setpoint s;
  const Pose p = poseAt(k);
  s.header().source_seq(seq ? static_cast<std::uint64_t>(k) : 0);
  s.enable(enable);
  s.pose().position_m({p.position.x(), p.position.y(), p.position.z()});
  s.pose().quaternion({p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()});
  const Vector6d L = legLengths(plant::example::sensors(), p);
  const Vector6d v = lengthJacobian(plant::example::sensors(), p) *
                     (Vector6d() << kSpeed, 0, 0, 0, 0, 0).finished();
  for (int n = 0; n < 6; ++n) {
    s.sensor_lengths_m()[n] = L(n);
    s.sensor_velocity_mps()[n] = v(n);
  }
  return s;
}

// One controller fed state k every cycle and setpoint k before it (`early`) or after it.
struct Fed {
  services::ControllerCycle c;
  bool seq;
  explicit Fed(bool with_seq) : c(Loop::controllerParams(M_PI / 2), true), seq(with_seq) {}
  Vector6d step(int k, bool early) {
    const std::int64_t t = static_cast<std::int64_t>(k) * 1'000'000;
    if (early) c.onSetpoint(setpointAt(k, seq, k > 1), t);
    REQUIRE(c.onState(stateAt(k), t) == control::StateUse::Apply);
    const services::ControllerStep s = c.cycle(t, true);
    if (!early) c.onSetpoint(setpointAt(k, seq, k > 1), t);
    REQUIRE(s.command);
    Vector6d f;
    for (int n = 0; n < 6; ++n) f(n) = s.command->force_n()[n];
    return f;
  }
};

}  // namespace

TEST_CASE("services' controller: a setpoint behind the state is carried to the state's sample",
          "[services][controller]") {
  Fed matched(true), racing(true), unaligned(false);
  double worst_racing = 0, worst_unaligned = 0;
  for (int k = 1; k <= 400; ++k) {
    // The race as measured in lockstep (about one sample in five early), irregular.
    const bool early = k < 3 || (k * 7919) % 5 == 0;
    const Vector6d f = matched.step(k, true);
    const Vector6d r = racing.step(k, early);
    const Vector6d u = unaligned.step(k, early);
    if (k > 50) {  // enabled and settled on the ramp
      worst_racing = std::max(worst_racing, (r - f).cwiseAbs().maxCoeff());
      worst_unaligned = std::max(worst_unaligned, (u - f).cwiseAbs().maxCoeff());
    }
  }
  REQUIRE(matched.c.law().state() == control::ControllerState::Enabled);
  REQUIRE(racing.c.law().state() == control::ControllerState::Enabled);
  INFO("worst force difference to the matched setpoints: carried "
       << worst_racing << " N, not carried " << worst_unaligned << " N");
  // The lengths' curvature over one period is ~1e-12 m: the carried setpoint is the matched one.
  CHECK(worst_racing < 0.01);
  // Without a sample to carry it to (the real-time planner's), the race shows as it did.
  CHECK(worst_unaligned > 1.0);
}
