// The loop closes over DDS and settles (lockstep clock: deterministic pacing, faster than
// real time). Asserts on what the test's own participant receives.
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <thread>

namespace hexapod {

TEST_CASE("closed loop over DDS: enable, move, settle on the target", "[integration]") {
  test::System sys(160, dds::ClockMode::Lockstep, "loop");
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5)) ==
          msg::ACK_COMPLETED);

  // Moves are rejected outside the configured workspace, before anything moves.
  CHECK(sys.command(msg::CMD_MOVE_ABSOLUTE, {0.5, 0, 0}) == msg::ACK_REJECTED);

  REQUIRE(sys.command(msg::CMD_MOVE_ABSOLUTE, {0.005, -0.003, 0.002}, {0, 0, 0.001}) ==
          msg::ACK_COMPLETED);
  // Settle: 1000 simulator steps (1 s simulated) after completion; the deployed inertia-weighted
  // law settles in ~0.5 s (the paper's plain law, PI zeros at 6 rad/s, needs ~2 s and fails the
  // bound below here: run with HEXAPOD_TEST_DEPLOY_DIR pointing at a copy with the plain law).
  const auto seq0 = sys.monitor->truth()->header().source_seq();
  REQUIRE(dds::Monitor::waitUntil(
      [&] { return sys.monitor->truth()->header().source_seq() > seq0 + 1000; },
      std::chrono::seconds(60)));
  const auto truth = sys.monitor->truth();
  const auto sp = sys.monitor->setpoint();
  REQUIRE(truth);
  REQUIRE(sp);
  const Vector6d err = difference(test::toPose(truth->pose()), test::toPose(sp->pose()));
  // Printed for the record (docs/control.md quotes it).
  WARN("steady-state error over DDS: position " << 1e6 * err.head<3>().norm() << " um, rotation "
                                                << 1e6 * err.tail<3>().norm() << " urad");
  // Issue 3's figure (ideal sensors: 5 nm quantisation only): < 0.05 um and 0.05 urad.
  CHECK(err.head<3>().norm() < 0.05e-6);
  CHECK(err.tail<3>().norm() < 0.05e-6);
  // The setpoint is the commanded target and the controller is still in force mode.
  CHECK_FALSE(sp->in_motion());
  const auto cmd = sys.monitor->command();
  REQUIRE(cmd);
  CHECK(cmd->mode() == msg::ACTUATOR_FORCE);
  // Every sample of the chain carries the sensor sample it descends from.
  CHECK(cmd->header().source_seq() > seq0);

  REQUIRE(sys.command(msg::CMD_DISABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5)) ==
          msg::ACK_COMPLETED);
  CHECK(dds::Monitor::waitUntil(
      [&] {
        auto c = sys.monitor->command();
        return c && c->mode() == msg::ACTUATOR_BRAKE;
      },
      std::chrono::seconds(5)));
}

}  // namespace hexapod
