// io::ActuatorHealth against a drive simulated here as the first-order lag it models: force
// steps of a PID, the brake transients and slow gravity changes pass; a dead, a partial and a
// saturated drive trip on the first status that shows them, naming the channel.
#include "hexapod/io/actuator_health.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod::io;

namespace {

/// A drive: first-order lag of tau per cycle T (exact discretisation), with a fault.
struct LagDrive {
  double tau = 3e-4, T = 1e-3;
  std::array<double, 6> f{};
  int dead = -1, partial = -1, stuck = -1;
  double stuck_at = 0;
  ActuatorStatus status;
  void step(const ActuatorDemand& d) {
    const double a = std::exp(-T / tau);
    for (std::size_t n = 0; n < 6; ++n) f[n] = d.force_n[n] + (f[n] - d.force_n[n]) * a;
    status.valid = true;
    ++status.cycle;
    status.brake_engaged = d.brake;
    status.force_n = f;
    if (dead >= 0) status.force_n[static_cast<std::size_t>(dead)] = 0;
    if (partial >= 0) status.force_n[static_cast<std::size_t>(partial)] *= 0.5;
    if (stuck >= 0) status.force_n[static_cast<std::size_t>(stuck)] = stuck_at;
  }
};

/// A demand like the controller's: gravity share, a PID ripple and 2 kN steps.
ActuatorDemand demandAt(int k, bool brake) {
  ActuatorDemand d;
  d.brake = brake;
  for (std::size_t n = 0; n < 6; ++n)
    d.force_n[n] = 8000 + 1500 * std::sin(0.01 * k + static_cast<double>(n)) +
                   ((k / 50) % 2 == 0 ? 2000.0 : -2000.0) + 100 * std::sin(0.7 * k);
  return d;
}

/// Runs `cycles` nominal cycles (with a brake engage and release), then the fault from
/// `fault_at` on; returns the cycle of the first verdict (-1: none) and the verdict.
int run(LagDrive& drive, int cycles, int fault_at, int which, ActuatorVerdict& v) {
  ActuatorHealth h(ActuatorHealthParams{});
  for (int k = 0; k < cycles; ++k) {
    if (k == fault_at) {
      if (which == 0) drive.dead = 2;
      if (which == 1) drive.partial = 4;
      if (which == 2) {
        drive.stuck = 0;
        drive.stuck_at = drive.f[0] + 3000;
      }
    }
    const bool brake = (k >= 100 && k < 140) || k < 5;
    const ActuatorDemand d = demandAt(k, brake);
    v = h.check(drive.status);
    if (v.code != ActuatorFaultCode::None) return k;
    h.demanded(d);
    drive.step(d);
  }
  return -1;
}

}  // namespace

TEST_CASE("actuator health: no trip over force steps, ripple and brake transients",
          "[io][health]") {
  LagDrive drive;
  ActuatorVerdict v;
  CHECK(run(drive, 2000, -1, -1, v) == -1);
  // The status while braked is not judged: a de-energised amplifier reports 0.
  ActuatorHealth h(ActuatorHealthParams{});
  ActuatorDemand d = demandAt(0, true);
  ActuatorStatus s;
  s.valid = true;
  for (std::uint64_t k = 1; k < 10; ++k) {
    s.cycle = k;
    s.brake_engaged = true;
    CHECK(h.check(s).code == ActuatorFaultCode::None);
    h.demanded(d);
  }
}

TEST_CASE("actuator health: dead, partial and stuck drives trip at once, named", "[io][health]") {
  for (int which = 0; which < 3; ++which) {
    LagDrive drive;
    ActuatorVerdict v;
    const int at = run(drive, 400, 325, which, v);
    INFO("fault " << which);
    // The fault acts from the cycle stepped at k = 325; its status is judged at k = 326.
    CHECK(at == 326);
    CHECK(v.code == ActuatorFaultCode::ForceMismatch);
    CHECK(v.channel == (which == 0 ? 2u : which == 1 ? 4u : 0u));
  }
  // A dead drive while braked (k < 5), then the release: the status of the first unbraked
  // cycle (judged at k = 6) re-seeds, the next one (k = 7) trips.
  LagDrive drive;
  drive.dead = 1;
  ActuatorVerdict v;
  CHECK(run(drive, 400, -1, -1, v) == 7);
  CHECK(v.channel == 1);
}

TEST_CASE("actuator health: the driver's saturated flag trips, named", "[io][health]") {
  ActuatorHealth h(ActuatorHealthParams{});
  ActuatorDemand d;
  d.brake = false;
  d.force_n.fill(1000);
  ActuatorStatus s;
  s.valid = true;
  s.brake_engaged = false;
  s.force_n.fill(1000);
  for (std::uint64_t k = 1; k <= 3; ++k) {
    s.cycle = k;
    CHECK(h.check(s).code == ActuatorFaultCode::None);
    h.demanded(d);
  }
  s.cycle = 4;
  s.saturated[5] = true;
  const ActuatorVerdict v = h.check(s);
  CHECK(v.code == ActuatorFaultCode::Saturated);
  CHECK(v.channel == 5);
  CHECK(h.tolerance(0) == Approx(300 + 0.05 * 1000));
}
