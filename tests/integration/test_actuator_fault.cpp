// An actuator dies while the platform moves (lockstep, the real processes, domain 110):
// FAULT_ACTUATOR_DEAD channel 1 (actuator 2) on hexapod/sim/Fault -> actuator_io brakes by
// itself within 5 simulator steps and says FAULT naming actuator 2, the controller follows
// with BRAKE; the platform holds; then the repair (FAULT_NONE channel 1), the TCS's
// CLEAR_FAULT + ENABLE and a move work. Steps are counted on the simulator's sequence (the
// status showing the dead drive, the feedback and the commands answering it), so a stalled
// host changes nothing that is asserted.
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace hexapod {

namespace {

constexpr std::uint64_t kNone = ~0ull;

void publishFault(dds::Writer<msg::SimFault>& w, std::uint64_t id, msg::SimFaultKind kind,
                  std::uint32_t channel, double value = 0) {
  msg::SimFault f;
  f.header().source_seq(id);
  f.header().publish_time_ns(dds::wallNs());
  f.command_id(id);
  f.kind(kind);
  f.channel(channel);
  f.value(value);
  w.write(f);
}

}  // namespace

TEST_CASE("actuator 2 dies while moving -> braked within 5 steps, named, cleared and moving again",
          "[integration][faults]") {
  test::System sys(110, dds::ClockMode::Lockstep, "actuator-fault");
  sys.start();
  REQUIRE(sys.ready());
  auto fault_out = sys.node->writer<msg::SimFault>(dds::topic::kSimFault, dds::qos::kCommand);
  std::atomic<std::uint64_t> dead_seen{kNone}, fb_fault{kNone}, fb_channel{kNone};
  std::atomic<bool> armed{false}, record_truth{false};
  std::mutex truth_mutex;
  std::vector<std::pair<std::uint64_t, Pose>> truths;  // while armed: step, true pose
  auto truth_in = sys.node->reader<msg::SimTruth>(
      dds::topic::kSimTruth, dds::qos::kLoop,
      [&](const msg::SimTruth& t, const dds::fdds::SampleInfo&) {
        if (!record_truth) return;
        std::lock_guard<std::mutex> l(truth_mutex);
        truths.emplace_back(t.header().source_seq(), test::toPose(t.pose()));
      });
  auto status_in = sys.node->reader<msg::SimActuatorStatus>(
      dds::topic::kSimActuatorStatus, dds::qos::kLoop,
      [&](const msg::SimActuatorStatus& s, const dds::fdds::SampleInfo&) {
        // The first status of a step run with the dead drive: force exactly 0, brakes open.
        if (armed && dead_seen == kNone && s.force_n()[1] == 0.0 && !s.brake_engaged())
          dead_seen = s.header().source_seq();
      });
  auto fb_in = sys.node->reader<msg::ActuatorFeedback>(
      dds::topic::kActuatorFeedback, dds::qos::kLoop,
      [&](const msg::ActuatorFeedback& f, const dds::fdds::SampleInfo&) {
        if (armed && fb_fault == kNone && f.fault_code() != 0 && f.mode() == msg::ACTUATOR_BRAKE) {
          fb_channel = f.fault_channel();
          fb_fault = f.header().source_seq();
        }
      });
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
          msg::ACK_COMPLETED);
  // Moving: 1 mm up, not waited for.
  msg::HexapodCommand move;
  move.kind(msg::CMD_MOVE_RELATIVE);
  move.target().translation_m({0, 0, 1e-3});
  sys.monitor->send(move);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        auto s = sys.monitor->setpoint();
        return s && s->in_motion();
      },
      std::chrono::seconds(10)));
  record_truth = true;  // from before the injection: the pose the drive died at
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  sys.monitor->recordCommands(true);
  armed = true;
  publishFault(*fault_out, 1, msg::FAULT_ACTUATOR_DEAD, 1);
  REQUIRE(dds::Monitor::waitUntil([&] { return fb_fault != kNone && dead_seen != kNone; },
                                  std::chrono::seconds(10)));
  // The controller's first BRAKE answering a sample at or after the dead drive's.
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        auto c = sys.monitor->command();
        return c && c->mode() == msg::ACTUATOR_BRAKE && c->header().source_seq() > dead_seen;
      },
      std::chrono::seconds(10)));
  // 1 s simulated (the truth's step, not wall time: lockstep runs at its own pace) held.
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        auto t = sys.monitor->truth();
        return t && t->header().source_seq() >= dead_seen + 1000;
      },
      std::chrono::seconds(60)));
  sys.monitor->recordCommands(false);
  armed = false;
  record_truth = false;
  std::uint64_t ctrl_brake = kNone, force_after = 0;
  for (const auto& r : sys.monitor->commands()) {
    if (!r.force_mode && r.source_seq >= dead_seen && ctrl_brake == kNone)
      ctrl_brake = r.source_seq;
    if (r.force_mode && ctrl_brake != kNone) ++force_after;
  }
  CHECK(force_after == 0);  // the controller stays in BRAKE
  INFO("dead drive first seen in the status of step " << dead_seen << ", actuator_io BRAKE at "
                                                      << fb_fault << ", controller BRAKE at "
                                                      << ctrl_brake);
  // actuator_io judges status s with the command answering s: the same step.
  CHECK(fb_fault >= dead_seen);
  CHECK(fb_fault - dead_seen <= 5);
  CHECK(fb_channel == 1);
  REQUIRE(ctrl_brake != kNone);
  CHECK(ctrl_brake - dead_seen <= 5);
  WARN("actuator_io brakes " << fb_fault - dead_seen << " steps, the controller "
                             << ctrl_brake - dead_seen << " steps after the dead drive showed");

  // Health: actuator_io FAULT naming actuator 2, the controller FAULT (ActuatorFault, 10).
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto h = sys.monitor->health();
        return h.count("actuator_io") && h.at("actuator_io").state() == msg::STATE_FAULT &&
               h.count("controller") && h.at("controller").state() == msg::STATE_FAULT;
      },
      std::chrono::seconds(5)));
  const auto health = sys.monitor->health();
  const msg::Health& ha = health.at("actuator_io");
  INFO("actuator_io: " << ha.text().to_string());
  CHECK(ha.reason() == msg::REASON_ACTUATOR_FAULT);
  CHECK(ha.error_code() == 1);  // io::ActuatorFaultCode::ForceMismatch
  CHECK_THAT(ha.text().to_string(), Catch::StartsWith("actuator 2 "));
  CHECK(health.at("controller").error_code() == 10);  // control::FaultCode::ActuatorFault

  // Held: the brakes keep the platform near where the drive died. The leg loses its load
  // before the brake bites and the payload then rings on the series springs (lightly
  // damped): the excursion is physics, bounded by the model (tests/unit/services/
  // test_actuator_faults.cpp: 2 |J^-1 e_n| dF/k (1 - cos(w T)), 93 um / 78 urad at 9.6 kN);
  // asserted here with the platform's motion at the fault on top.
  std::optional<Pose> before;
  double max_m = 0, max_rad = 0;
  std::size_t samples = 0;
  {
    std::lock_guard<std::mutex> l(truth_mutex);
    std::uint64_t before_seq = 0;  // the newest step before the dead drive showed
    for (const auto& [seq, pose] : truths)
      if (seq < dead_seen && seq >= before_seq) {
        before = pose;
        before_seq = seq;
      }
    for (const auto& [seq, pose] : truths) {
      if (!before || seq < dead_seen || seq > dead_seen + 1000) continue;
      const Vector6d e = difference(pose, *before);
      max_m = std::max(max_m, e.head<3>().norm());
      max_rad = std::max(max_rad, e.tail<3>().norm());
      ++samples;
    }
  }
  INFO(truths.size() << " truths, " << (truths.empty() ? 0 : truths.front().first) << ".."
                     << (truths.empty() ? 0 : truths.back().first));
  REQUIRE(before);
  INFO("excursion over 1 s held: " << 1e6 * max_m << " um, " << 1e6 * max_rad << " urad ("
                                   << samples << " samples)");
  CHECK(samples > 900);
  CHECK(max_m < 150e-6);
  CHECK(max_rad < 150e-6);
  WARN("excursion over 1 s held: " << 1e6 * max_m << " um, " << 1e6 * max_rad << " urad");
  CHECK(sys.monitor->command()->mode() == msg::ACTUATOR_BRAKE);

  // Recovery: the drive repaired, the TCS clears and enables, a move completes.
  publishFault(*fault_out, 2, msg::FAULT_NONE, 1);
  msg::AckResult cleared = msg::ACK_IN_PROGRESS;
  dds::Monitor::waitUntil(
      [&] {  // rejected until the planner has latched the controller's fault
        cleared = sys.command(msg::CMD_CLEAR_FAULT, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5));
        return cleared == msg::ACK_COMPLETED;
      },
      std::chrono::seconds(10));
  REQUIRE(cleared == msg::ACK_COMPLETED);
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
          msg::ACK_COMPLETED);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto h = sys.monitor->health();
        return h.count("actuator_io") && h.at("actuator_io").state() == msg::STATE_ENABLED;
      },
      std::chrono::seconds(5)));
  CHECK(sys.command(msg::CMD_MOVE_RELATIVE, {0, 0, -2e-4}, {0, 0, 0}, std::chrono::seconds(30)) ==
        msg::ACK_COMPLETED);
  const auto h = sys.monitor->health();
  CHECK(h.at("controller").state() == msg::STATE_ENABLED);
  CHECK(h.at("actuator_io").state() == msg::STATE_ENABLED);
}

}  // namespace hexapod
