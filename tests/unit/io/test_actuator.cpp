// actuator_io's logic without DDS: every command checked before the driver sees it (content,
// sequence against the drive's hardware cycle, the own stall), the health latch and its
// release, and the amplifier watchdog, with a fake driver that records what it was told.
#include "hexapod/io/actuator.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <vector>

using namespace hexapod::io;

namespace {

/// Records demands; reports a healthy drive at `cycle` (its force is the last demand).
class FakeActuatorDriver final : public ActuatorDriver {
 public:
  std::vector<ActuatorDemand> written;
  ActuatorStatus st;
  bool follow = true;  // status force = the demand (a healthy drive)
  FakeActuatorDriver() { st.valid = true; }
  void write(const ActuatorDemand& d) override {
    written.push_back(d);
    if (follow) st.force_n = d.force_n;
    st.brake_engaged = d.brake;
  }
  ActuatorStatus status() const override { return st; }
  std::string name() const override { return "fake"; }
};

ActuatorLimits limits() {
  ActuatorLimits l;
  l.force_limit_n = 3e4;
  l.command_timeout_s = 0.005;
  return l;
}

ActuatorRequest forceRequest(std::uint64_t seq, double f = 1000) {
  ActuatorRequest r;
  r.source_seq = seq;
  r.source_time_ns = 1000 * seq;
  r.mode = kModeForce;
  r.controller_state = kControllerEnabled;
  r.force_n.fill(f);
  return r;
}

ActuatorRequest brakeRequest(std::uint64_t seq, std::uint32_t state = 2, double f = 1000) {
  ActuatorRequest r = forceRequest(seq, f);
  r.mode = kModeBrake;
  r.controller_state = state;
  return r;
}

/// What the controller sends first after start: BRAKE, disabled (a controller found enabled
/// at actuator_io's start latches StartedEnabled).
void greet(ActuatorOutput& out, std::uint64_t seq, double t) {
  REQUIRE(out.command(brakeRequest(seq, 0), t) == Refusal::None);
}

}  // namespace

TEST_CASE("actuator demand: mode and sequence passed, forces as given", "[io]") {
  ActuatorRequest r = forceRequest(7);
  r.force_n = {1e3, 2e4, -2e4, 3e4, -2.9e4, 0};
  ActuatorDemand d;
  toDemand(r, d);
  CHECK_FALSE(d.brake);
  CHECK(d.source_seq == 7);
  CHECK(d.source_time_ns == 7000);
  CHECK(d.force_n[1] == 2e4);
  r.mode = kModeBrake;
  toDemand(r, d);
  CHECK(d.brake);
  CHECK(d.force_n[3] == 3e4);  // brake keeps the holding forces
}

TEST_CASE("actuator output: a bad command is refused and counted, none reaches the driver",
          "[io][refuse]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  amp.st.cycle = 10;
  greet(out, 10, 1.000);
  REQUIRE(out.command(forceRequest(10), 1.000) == Refusal::None);
  REQUIRE(amp.written.size() == 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    ActuatorRequest r;
    Refusal why;
  };
  std::vector<Bad> bad;
  ActuatorRequest r = forceRequest(10);
  r.force_n[3] = nan;
  bad.push_back({r, Refusal::NonFinite});
  r = forceRequest(10);
  r.force_n[2] = std::numeric_limits<double>::infinity();
  bad.push_back({r, Refusal::NonFinite});
  r = forceRequest(10);
  r.force_n[5] = -3.0001e4;  // refused, never clamped
  bad.push_back({r, Refusal::OverLimit});
  r = forceRequest(10);
  r.mode = 7;
  bad.push_back({r, Refusal::BadMode});
  r = forceRequest(10);
  r.controller_state = 9;
  bad.push_back({r, Refusal::BadState});
  r = forceRequest(10);
  r.controller_state = 2;  // FORCE from a faulted controller
  bad.push_back({r, Refusal::BadState});
  bad.push_back({forceRequest(9), Refusal::OutOfSequence});
  bad.push_back({forceRequest(12), Refusal::Ahead});
  bad.push_back({brakeRequest(~0ull), Refusal::Ahead});
  double t = 1.000;
  for (const auto& b : bad) {
    t += 1e-4;
    CHECK(out.command(b.r, t) == b.why);
  }
  CHECK(amp.written.size() == 2);  // none applied
  CHECK(out.refused() == bad.size());
  CHECK(out.refused(Refusal::NonFinite) == 2);
  CHECK(out.refused(Refusal::BadState) == 2);
  CHECK(out.lastRefusal() == Refusal::Ahead);
  CHECK_FALSE(out.demand().brake);  // the last good demand stays
  CHECK(out.demand().force_n[0] == 1000);
  CHECK_FALSE(out.latched());
  // Refused commands do not feed the watchdog: 5 ms after the last good one it brakes.
  CHECK(out.watchdog(1.0051));
  CHECK(amp.written.back().brake);
  // A BRAKE above the limit is still a brake: applied, its holding forces clamped.
  ActuatorRequest b = brakeRequest(10, 1);
  b.force_n[0] = 4e4;
  CHECK(out.command(b, 1.006) == Refusal::None);
  CHECK(amp.written.back().brake);
  CHECK(amp.written.back().force_n[0] == 3e4);
}

TEST_CASE("actuator output: a FORCE command older than one hardware cycle is dropped",
          "[io][age]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  amp.st.cycle = 100;
  greet(out, 99, 1.0);
  CHECK(out.command(forceRequest(99), 1.0) == Refusal::None);  // answering the cycle before
  CHECK(out.command(forceRequest(100), 1.001) == Refusal::None);
  CHECK(out.command(forceRequest(101), 1.001) == Refusal::None);  // the status not there yet
  amp.st.cycle = 103;
  CHECK(out.command(forceRequest(101), 1.002) == Refusal::Stale);
  CHECK(amp.written.size() == 4);
  // A brake answering an old sample is still applied (the controller's keep-alive).
  CHECK(out.command(brakeRequest(101, 1), 1.003) == Refusal::None);
  CHECK(amp.written.back().brake);
  // Before the drive reported anything: FORCE refused, BRAKE applied.
  FakeActuatorDriver fresh;
  fresh.st.valid = false;
  ActuatorOutput out2(fresh, limits());
  CHECK(out2.command(forceRequest(1), 1.0) == Refusal::NoStatus);
  CHECK(out2.command(brakeRequest(1), 1.0) == Refusal::None);
  // The hardware restarted (its cycle went back): the sequence starts again, and the drive
  // stays braked (latched) until the operator's clear + enable.
  amp.st.cycle = 2;
  CHECK(out.command(forceRequest(2), 1.004) == Refusal::None);
  CHECK(out.fault().code == ActuatorFaultCode::DriveRestarted);
  CHECK(amp.written.back().brake);
}

TEST_CASE("actuator output: a second writer is refused while the controller's is alive",
          "[io][writer]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  amp.st.cycle = 10;
  constexpr std::uint64_t kController = 7, kIntruder = 9;
  auto from = [](ActuatorRequest r, std::uint64_t w) {
    r.writer = w;
    return r;
  };
  REQUIRE(out.command(from(brakeRequest(10, 0), kController), 1.0) == Refusal::None);
  REQUIRE(out.command(from(forceRequest(10), kController), 1.001) == Refusal::None);
  // Well-formed, current, within limits, but not the controller's: neither FORCE nor BRAKE.
  const auto written = amp.written.size();
  CHECK(out.command(from(forceRequest(10, 2e4), kIntruder), 1.002) == Refusal::OtherWriter);
  CHECK(out.command(from(brakeRequest(10, 1), kIntruder), 1.003) == Refusal::OtherWriter);
  CHECK(amp.written.size() == written);
  CHECK(out.refused(Refusal::OtherWriter) == 2);
  CHECK(out.command(from(forceRequest(10), kController), 1.004) == Refusal::None);
  // The controller silent for a watchdog period (killed): a restarted one, a new writer, is
  // heard again (it then needs clear + enable like any restart).
  amp.st.cycle = 30;
  CHECK(out.command(from(brakeRequest(30, 0), kIntruder), 1.004 + 0.006) == Refusal::None);
}

TEST_CASE("actuator output: after its own stall the queued commands are not applied",
          "[io][stall]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  double t = 1.0;
  amp.st.cycle = 1;
  greet(out, 1, t);
  for (std::uint64_t k = 1; k <= 10; ++k, t += 1e-3) {
    amp.st.cycle = k;
    REQUIRE(out.command(forceRequest(k), t) == Refusal::None);
  }
  // SIGSTOP for 100 ms: on SIGCONT the commands queued meanwhile come in a burst, each with
  // a status from the same time (the socket kept them in order).
  t += 0.1;
  const std::size_t before = amp.written.size();
  for (std::uint64_t k = 11; k <= 20; ++k, t += 2e-5) {
    amp.st.cycle = k;
    CHECK(out.command(forceRequest(k), t) != Refusal::None);
  }
  CHECK(out.stalls() == 1);
  CHECK(out.latched());  // 100 ms > stall_fault_s
  CHECK(out.fault().code == ActuatorFaultCode::Stalled);
  for (std::size_t i = before; i < amp.written.size(); ++i) CHECK(amp.written[i].brake);
  CHECK(out.refused(Refusal::Quarantine) == 10);
  // A 12 ms stall (the host): brakes and drops what it finds, no latch.
  FakeActuatorDriver amp2;
  ActuatorOutput out2(amp2, limits());
  amp2.st.cycle = 1;
  greet(out2, 1, 1.0);
  REQUIRE(out2.command(forceRequest(1), 1.0) == Refusal::None);
  amp2.st.cycle = 13;
  CHECK(out2.command(forceRequest(2), 1.012) == Refusal::Stale);
  CHECK(out2.stalls() == 1);
  CHECK_FALSE(out2.latched());
  CHECK(amp2.written.back().brake);
  CHECK(out2.command(forceRequest(13), 1.0125) == Refusal::Quarantine);
  amp2.st.cycle = 19;
  CHECK(out2.command(forceRequest(19), 1.018) == Refusal::None);  // live again
  CHECK_FALSE(amp2.written.back().brake);
  // In lockstep there is no wall-clock stall: the simulator paces the loop.
  ActuatorLimits l = limits();
  l.lockstep = true;
  FakeActuatorDriver amp3;
  ActuatorOutput out3(amp3, l);
  amp3.st.cycle = 1;
  greet(out3, 1, 1.0);
  REQUIRE(out3.command(forceRequest(1), 1.0) == Refusal::None);
  amp3.st.cycle = 2;
  CHECK(out3.command(forceRequest(2), 9.0) == Refusal::None);
  CHECK(out3.stalls() == 0);
}

TEST_CASE("actuator output: a drive fault latches the brake; the enable edge releases it",
          "[io][latch]") {
  FakeActuatorDriver amp;
  ActuatorLimits l = limits();
  l.lockstep = true;
  ActuatorOutput out(amp, l);
  std::uint64_t k = 1;
  amp.st.cycle = 1;
  greet(out, 1, 0.0);
  for (; k <= 5; ++k) {
    amp.st.cycle = k;
    REQUIRE(out.command(forceRequest(k, 8000), 0.0) == Refusal::None);
  }
  amp.follow = false;
  amp.st.force_n[1] = 0;  // actuator 2 dead
  amp.st.cycle = k;
  CHECK(out.command(forceRequest(k, 8000), 0.0) == Refusal::None);
  REQUIRE(out.latched());
  CHECK(out.fault().code == ActuatorFaultCode::ForceMismatch);
  CHECK(out.fault().channel == 1);
  CHECK(out.fault().applied_n == 0);
  CHECK(out.fault().expected_n == Approx(8000).epsilon(0.01));
  CHECK(amp.written.back().brake);
  // Latched: the controller's commands are accepted but braked, also after it is enabled
  // again while the drive is still bad.
  ++k;
  amp.st.cycle = k;
  CHECK(out.command(brakeRequest(k, 2, 8000), 0.0) == Refusal::None);
  CHECK(amp.written.back().brake);
  ++k;
  amp.st.cycle = k;
  CHECK(out.command(forceRequest(k, 8000), 0.0) == Refusal::None);
  CHECK(out.latched());
  CHECK(amp.written.back().brake);
  // The drive repaired, the controller cleared (Fault -> Disabled) and enabled: released.
  amp.st.force_n.fill(8000);
  for (const std::uint32_t state : {2u, 0u, 1u}) {
    ++k;
    amp.st.cycle = k;
    const ActuatorRequest r = state == 1 ? forceRequest(k, 8000) : brakeRequest(k, state, 8000);
    CHECK(out.command(r, 0.0) == Refusal::None);
  }
  CHECK_FALSE(out.latched());
  CHECK_FALSE(amp.written.back().brake);
  CHECK(out.faultChanges() == 2);
}

TEST_CASE("actuator output: started under an enabled controller it brakes until clear + enable",
          "[io][latch]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  amp.st.cycle = 1;
  CHECK(out.command(forceRequest(1), 1.0) == Refusal::None);
  CHECK(out.fault().code == ActuatorFaultCode::StartedEnabled);
  CHECK(amp.written.back().brake);
  amp.st.cycle = 2;
  CHECK(out.command(forceRequest(2), 1.001) == Refusal::None);
  CHECK(amp.written.back().brake);
  amp.st.cycle = 3;
  CHECK(out.command(brakeRequest(3, 0), 1.002) == Refusal::None);  // the TCS: clear ...
  amp.st.cycle = 4;
  CHECK(out.command(forceRequest(4), 1.003) == Refusal::None);  // ... + enable
  CHECK_FALSE(out.latched());
  CHECK_FALSE(amp.written.back().brake);
}

TEST_CASE("actuator output: a drive whose status stops updating is a fault", "[io][silent]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  amp.st.cycle = 1;
  amp.st.age_s = 2e-4;
  greet(out, 1, 1.0);
  REQUIRE(out.command(forceRequest(1), 1.0) == Refusal::None);
  amp.st.age_s = 6e-3;  // late by a host stall: not a fault yet (a late status is a hold)
  CHECK(out.command(forceRequest(1), 1.001) == Refusal::None);
  CHECK(out.fault().code == ActuatorFaultCode::None);
  amp.st.age_s = 60e-3;  // silent for longer than stall_fault_s (50 ms): latched
  CHECK(out.command(forceRequest(1), 1.002) == Refusal::None);
  CHECK(out.fault().code == ActuatorFaultCode::DriveSilent);
  CHECK(amp.written.back().brake);
  CHECK(out.fault().channel == kAllActuators);
  // BRAKE commands (the controller's timer while the simulator stalls) judge no silence.
  FakeActuatorDriver amp3;
  ActuatorOutput out3(amp3, limits());
  amp3.st.cycle = 1;
  greet(out3, 1, 1.0);
  REQUIRE(out3.command(forceRequest(1), 1.0) == Refusal::None);
  amp3.st.age_s = 8e-3;
  CHECK(out3.command(brakeRequest(1, 1), 1.001) == Refusal::None);
  CHECK_FALSE(out3.latched());
  // Lockstep: a silent status freezes the simulator (it steps on accepted drives only); the
  // commands running ahead are refused, a garbage sample far ahead latches nothing.
  ActuatorLimits l = limits();
  l.lockstep = true;
  FakeActuatorDriver amp2;
  ActuatorOutput out2(amp2, l);
  amp2.st.cycle = 1;
  amp2.st.age_s = 10;
  greet(out2, 1, 0.0);
  REQUIRE(out2.command(forceRequest(1), 0.0) == Refusal::None);
  CHECK(out2.command(forceRequest(2), 0.0) == Refusal::None);
  CHECK(out2.command(forceRequest(1000), 0.0) == Refusal::Ahead);
  CHECK_FALSE(out2.latched());
}

TEST_CASE("actuator output: the watchdog brakes when no command is accepted for 5 ms", "[io]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  CHECK(out.stale());
  CHECK(out.watchdog(0.0));  // no command ever: brake at once
  REQUIRE(amp.written.size() == 1);
  CHECK(amp.written.back().brake);
  amp.st.cycle = 1;
  greet(out, 1, 0.002);
  CHECK(out.command(forceRequest(1), 0.002) == Refusal::None);
  CHECK_FALSE(out.stale());
  CHECK_FALSE(out.watchdog(0.0069));
  CHECK(amp.written.size() == 3);
  CHECK(out.watchdog(0.00701));
  REQUIRE(amp.written.size() == 4);
  CHECK(amp.written.back().brake);
  CHECK(amp.written.back().source_seq == 1);
  CHECK(amp.written.back().force_n[0] == 1000);
  CHECK(out.stale());
  CHECK(out.watchdog(0.0121));
  CHECK(amp.written.size() == 5);
  CHECK(out.stalls() == 0);
  amp.st.cycle = 2;
  CHECK(out.command(forceRequest(2), 0.0122) == Refusal::None);
  CHECK_FALSE(amp.written.back().brake);
  out.brake();
  CHECK(amp.written.back().brake);
}

TEST_CASE("actuator limits are validated naming the field", "[io]") {
  FakeActuatorDriver amp;
  ActuatorLimits l = limits();
  l.force_limit_n = 0;
  CHECK_THROWS_WITH(ActuatorOutput(amp, l), Catch::Contains("force_limit_n"));
  l = limits();
  l.command_timeout_s = -1;
  CHECK_THROWS_WITH(ActuatorOutput(amp, l), Catch::Contains("command_timeout_s"));
  l = limits();
  l.stall_fault_s = 0.004;
  CHECK_THROWS_WITH(ActuatorOutput(amp, l), Catch::Contains("stall_fault_s"));
  l = limits();
  l.health.servo_time_constant_s = 0;
  CHECK_THROWS_WITH(ActuatorOutput(amp, l), Catch::Contains("servo_time_constant_s"));
  l = limits();
  l.health.force_relative = 0.6;
  CHECK_THROWS_WITH(ActuatorOutput(amp, l), Catch::Contains("force_relative"));
}
