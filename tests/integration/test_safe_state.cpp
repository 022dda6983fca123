// Killing the state estimator makes the controller stop commanding motion by itself (its own
// staleness timer), seen in the controller's own published commands. Lockstep: what is asserted
// (a brake comes, no force after it, the fault latches) must not depend on how busy the machine
// is. In real time the same timer fires after state_timeout_ms (4 ms) + check_period_ms (0.5 ms);
// in lockstep after lockstep_timeout_ms (500 ms). The figure is printed, not asserted: how soon
// a loaded machine runs the timer is a benchmark's question, not this test's.
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <csignal>
#include <optional>
#include <thread>

namespace hexapod {

TEST_CASE("state_estimator killed -> controller brakes by its own timer and stays braked",
          "[integration]") {
  test::System sys(163, dds::ClockMode::Lockstep, "safe-state");
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.enableAndWaitForForce());
  std::optional<msg::ActuatorCommand> cmd = sys.monitor->command();
  REQUIRE(cmd);
  REQUIRE(cmd->mode() == msg::ACTUATOR_FORCE);

  sys.monitor->recordCommands(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::uint64_t t_kill = dds::wallNs();
  REQUIRE(sys.group.signal("state_estimator", SIGKILL));
  // Until the newest command is a brake (lockstep: ~0.5 s after the kill), then 300 ms more to
  // see that no force follows it. Which commands came after the kill is judged below.
  dds::Monitor::waitUntil(
      [&] {
        auto c = sys.monitor->command();
        return c && c->mode() == msg::ACTUATOR_BRAKE;
      },
      std::chrono::seconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sys.monitor->recordCommands(false);
  const auto records = sys.monitor->commands();
  REQUIRE(!records.empty());

  // The last platform state the controller could have used left the estimator before the kill.
  std::uint64_t first_brake = 0, last_force_after_kill = 0;
  for (const auto& r : records) {
    if (r.publish_ns < t_kill) continue;
    if (!r.force_mode && first_brake == 0) first_brake = r.publish_ns;
    if (r.force_mode) last_force_after_kill = r.publish_ns;
  }
  REQUIRE(first_brake != 0);
  const double brake_ms = static_cast<double>(first_brake - t_kill) * 1e-6;
  // What must never happen is a controller that keeps commanding force without its estimator.
  WARN("first brake command " << brake_ms
                              << " ms after the kill (lockstep timeout 500 ms; real time: 4.5 ms)");
  if (last_force_after_kill) {
    INFO("last force command " << static_cast<double>(last_force_after_kill - t_kill) * 1e-6
                               << " ms after the kill");
    CHECK(last_force_after_kill < first_brake);
  }
  // And it stays braked: a stale-input fault latched (2 sensors, or 3 setpoint), or Disabled
  // when the planner, which faults without a valid pose, dropped enable first. Either way the
  // first brake above came from the controller's own timer. The latch comes stale_fault_after
  // (250 ms) after the brake; this participant may still be working through the hold commands
  // before it: wait for the newest.
  dds::Monitor::waitUntil(
      [&] {
        auto c = sys.monitor->command();
        return c && c->state() != 1;
      },
      std::chrono::seconds(3));
  cmd = sys.monitor->command();
  REQUIRE(cmd);
  CHECK(cmd->mode() == msg::ACTUATOR_BRAKE);
  INFO("state " << cmd->state() << ", fault " << cmd->fault_code());
  CHECK(cmd->state() != 1);
  CHECK((cmd->fault_code() == 2 || cmd->fault_code() == 3 ||
         (cmd->state() == 0 && cmd->fault_code() == 0)));

  // Health is keyed by service: the controller's own instance says why it brakes, as a code.
  dds::Monitor::waitUntil(
      [&] {
        const auto h = sys.monitor->health();
        const auto it = h.find("controller");
        return it != h.end() && it->second.state() != msg::STATE_ENABLED;
      },
      std::chrono::seconds(3));
  const auto health = sys.monitor->health();
  REQUIRE(health.count("controller"));
  const msg::Health& hc = health.at("controller");
  INFO("controller Health: state " << hc.state() << " reason " << hc.reason() << " code "
                                   << hc.error_code() << " text " << hc.text().to_string());
  if (hc.state() == msg::STATE_FAULT) {
    CHECK(hc.reason() == msg::REASON_CONTROL_FAULT);
    CHECK(hc.error_code() != 0);
    CHECK_FALSE(hc.text().to_string().empty());  // control::toString(fault), set at the change
  } else {
    CHECK(hc.state() == msg::STATE_DISABLED);
    CHECK(hc.reason() != msg::REASON_CONTROL_FAULT);
  }
  for (const char* s :
       {"hexapod_sim", "encoder_io", "controller", "actuator_io", "trajectory_planner"}) {
    INFO(s);
    REQUIRE(health.count(s));
    CHECK(health.at(s).service().to_string() == s);  // one instance per service, its own key
  }
}

}  // namespace hexapod
