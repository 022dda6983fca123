// actuator_io's logic without DDS: command -> demand (force limits, mode, non-finite) and the
// amplifier watchdog, with a fake driver that records what it was told.
#include "hexapod/io/actuator.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <vector>

using namespace hexapod::io;

namespace {

class FakeActuatorDriver final : public ActuatorDriver {
 public:
  std::vector<ActuatorDemand> written;
  void write(const ActuatorDemand& d) override { written.push_back(d); }
  ActuatorStatus status() const override { return {}; }
  std::string name() const override { return "fake"; }
};

ActuatorLimits limits() {
  ActuatorLimits l;
  l.force_limit_n = 3e4;
  l.command_timeout_s = 0.02;
  return l;
}

ActuatorRequest forceRequest(std::uint64_t seq, double f = 1000) {
  ActuatorRequest r;
  r.source_seq = seq;
  r.source_time_ns = 1000 * seq;
  r.force_mode = true;
  r.force_n.fill(f);
  return r;
}

}  // namespace

TEST_CASE("actuator demand: forces clamped per channel, mode passed, sequence kept", "[io]") {
  ActuatorRequest r = forceRequest(7);
  r.force_n = {1e3, 4e4, -4e4, 3e4, -2.9e4, 0};
  ActuatorDemand d;
  REQUIRE(toDemand(limits(), r, d));
  CHECK_FALSE(d.brake);
  CHECK(d.source_seq == 7);
  CHECK(d.source_time_ns == 7000);
  CHECK(d.force_n[0] == 1e3);
  CHECK(d.force_n[1] == 3e4);
  CHECK(d.force_n[2] == -3e4);
  CHECK(d.force_n[3] == 3e4);
  CHECK(d.force_n[4] == -2.9e4);
  r.force_mode = false;
  REQUIRE(toDemand(limits(), r, d));
  CHECK(d.brake);
  CHECK(d.force_n[1] == 3e4);  // brake keeps the (limited) holding forces
}

TEST_CASE("actuator demand: a non-finite force brakes", "[io]") {
  ActuatorRequest r = forceRequest(1);
  r.force_n[3] = std::numeric_limits<double>::quiet_NaN();
  ActuatorDemand d;
  CHECK_FALSE(toDemand(limits(), r, d));
  CHECK(d.brake);
  CHECK(d.force_n[3] == 0);
  CHECK(d.force_n[2] == 1000);
}

TEST_CASE("actuator output: every command goes to the driver; the watchdog brakes when stale",
          "[io]") {
  FakeActuatorDriver amp;
  ActuatorOutput out(amp, limits());
  CHECK(out.stale());
  // No command ever: the watchdog brakes at once.
  CHECK(out.watchdog(0.0));
  REQUIRE(amp.written.size() == 1);
  CHECK(amp.written.back().brake);

  CHECK(out.command(forceRequest(1), 1.000));
  REQUIRE(amp.written.size() == 2);
  CHECK_FALSE(amp.written.back().brake);
  CHECK_FALSE(out.stale());
  // 19 ms later: still within the timeout, nothing written.
  CHECK_FALSE(out.watchdog(1.019));
  CHECK(amp.written.size() == 2);
  // Past it: brake, keeping the sequence and forces of the last command; repeated while stale.
  CHECK(out.watchdog(1.0201));
  REQUIRE(amp.written.size() == 3);
  CHECK(amp.written.back().brake);
  CHECK(amp.written.back().source_seq == 1);
  CHECK(amp.written.back().force_n[0] == 1000);
  CHECK(out.stale());
  CHECK(out.watchdog(1.041));
  CHECK(amp.written.size() == 4);
  // A fresh command releases it.
  CHECK(out.command(forceRequest(2), 1.05));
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
}
