// The sensor cross-check over the real topics: the system moving in lockstep, a 5 um jump on
// sensor 3 published on hexapod/sim/Fault -> within 5 simulated steps of the first sample that
// carries it the controller commands BRAKE and state_estimator's Health names sensor 3; the
// brake holds for 1 s; the channel cleared (FAULT_NONE, channel index 2) + the TCS clear /
// enable + a move complete. Lockstep: the figures are simulated steps, whatever the machine's
// load. Domain 100 (the sensors helper's).
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

namespace hexapod {

TEST_CASE("cross-check: a 5 um jump on sensor 3 brakes within 5 steps, held, cleared, moves",
          "[integration][faults]") {
  test::System sys(100, dds::ClockMode::Lockstep, "cross-check");
  // The deployed config leaves the check off (docs/faults.md): a copy of deploy/ with it on.
  const std::string deploy = sys.options.log_dir + "/deploy";
  std::filesystem::copy(
      sys.options.deploy_dir, deploy,
      std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  {
    const std::string cfg = deploy + "/services/state_estimator.pbtxt";
    std::ifstream in(cfg);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    // On in the deployed file; a copy turned off for a trial is turned on again.
    const std::string off = "enabled: false";
    if (const auto at = s.find(off); at != std::string::npos)
      s.replace(at, off.size(), "enabled: true ");
    REQUIRE(s.find("enabled: true") != std::string::npos);
    std::ofstream(cfg) << s;
  }
  sys.options.deploy_dir = deploy;
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
          msg::ACK_COMPLETED);
  auto estimatorText = [&] {
    const auto h = sys.monitor->health();
    const auto it = h.find("state_estimator");
    return it == h.end() ? std::string() : it->second.text().to_string();
  };
  // Armed once the brake is released, settled and the baseline learned (120 samples).
  REQUIRE(dds::Monitor::waitUntil([&] { return estimatorText() == "cross-check armed"; },
                                  std::chrono::seconds(20)));

  // Per simulator step: measured - true length of sensor 3 (index 2), to find the first sample
  // that carries the jump.
  std::mutex m;
  std::map<std::uint64_t, double> measured, truth;
  auto lengths = sys.node->reader<msg::SensorLengths>(
      dds::topic::kSensorLengths, dds::qos::kLoop,
      [&](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> l(m);
        measured[s.header().source_seq()] = s.length_m()[2];
      });
  auto truths =
      sys.node->reader<msg::SimTruth>(dds::topic::kSimTruth, dds::qos::kLoop,
                                      [&](const msg::SimTruth& t, const dds::fdds::SampleInfo&) {
                                        std::lock_guard<std::mutex> l(m);
                                        truth[t.header().source_seq()] = t.sensor_lengths_m()[2];
                                      });
  auto faults = sys.node->writer<msg::SimFault>(dds::topic::kSimFault, dds::qos::kCommand);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery of the new endpoints

  // Moving: a relative move of 5 mm (not waited for).
  msg::HexapodCommand move;
  move.kind(msg::CMD_MOVE_RELATIVE);
  move.target().translation_m({5e-3, 0, 0});
  sys.monitor->send(move);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sys.monitor->recordCommands(true);
  msg::SimFault f;
  f.command_id(1);
  f.kind(msg::FAULT_SENSOR_JUMP);
  f.channel(2);
  f.value(5e-6);
  faults->write(f);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        auto c = sys.monitor->command();
        return c && c->mode() == msg::ACTUATOR_BRAKE;
      },
      std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // held for 1 s
  sys.monitor->recordCommands(false);

  std::uint64_t first_jump = 0;
  {
    std::lock_guard<std::mutex> l(m);
    for (const auto& [seq, v] : measured) {
      const auto t = truth.find(seq);
      if (t != truth.end() && std::abs(v - t->second - 5e-6) < 1e-6) {
        first_jump = seq;
        break;
      }
    }
  }
  REQUIRE(first_jump != 0);
  std::uint64_t first_brake = 0;
  bool force_after_brake = false;
  for (const auto& r : sys.monitor->commands()) {
    if (r.source_seq < first_jump) continue;
    if (!r.force_mode && first_brake == 0) first_brake = r.source_seq;
    if (r.force_mode && first_brake != 0) force_after_brake = true;
  }
  REQUIRE(first_brake != 0);
  WARN("first sample with the jump: step " << first_jump << "; first BRAKE command: step "
                                           << first_brake << " (" << first_brake - first_jump
                                           << " steps)");
  CHECK(first_brake - first_jump <= 5);
  CHECK_FALSE(force_after_brake);
  const std::string text = estimatorText();
  INFO("state_estimator Health text: " << text);
  CHECK(text.rfind("sensor 3: cross-check ", 0) == 0);
  {
    const auto h = sys.monitor->health();
    REQUIRE(h.count("state_estimator"));
    CHECK(h.at("state_estimator").reason() == msg::REASON_SENSOR_CHANNEL);
    CHECK(h.at("state_estimator").state() == msg::STATE_DISABLED);
  }
  auto c = sys.monitor->command();
  REQUIRE(c);
  CHECK(c->mode() == msg::ACTUATOR_BRAKE);

  // Clear that channel only; the estimate becomes valid once sensor 3 agrees again (under the
  // brake, after the payload's ring-down on the springs); then the TCS's clear and enable.
  f.command_id(2);
  f.kind(msg::FAULT_NONE);
  f.channel(2);
  f.value(0);
  faults->write(f);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        auto s = sys.monitor->state();
        const auto h = sys.monitor->health();
        const auto it = h.find("state_estimator");
        return s && s->valid() && it != h.end() && it->second.state() == msg::STATE_ENABLED;
      },
      std::chrono::seconds(20)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // Health of the others follows
  CHECK(sys.command(msg::CMD_CLEAR_FAULT, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
        msg::ACK_COMPLETED);
  REQUIRE(sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
          msg::ACK_COMPLETED);
  CHECK(sys.command(msg::CMD_MOVE_RELATIVE, {1e-3, 0, 0}, {0, 0, 0}, std::chrono::seconds(60)) ==
        msg::ACK_COMPLETED);
  c = sys.monitor->command();
  REQUIRE(c);
  CHECK(c->mode() == msg::ACTUATOR_FORCE);
  CHECK(estimatorText().rfind("sensor 3", 0) != 0);
}

}  // namespace hexapod
