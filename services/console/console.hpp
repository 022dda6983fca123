#pragma once
// hexapod-console: the operator console (README.md).
//   reads:   hexapod/PlatformState, SensorLengths, Setpoint, ActuatorCommand, ActuatorFeedback,
//            sim/Truth (monitor QoS: best effort, latest kept), HexapodStatus, HexapodEvent,
//            CommandAck (its own), Health (every service)
//   writes:  hexapod/HexapodCommand (through the TCS client, hexapodctl's), hexapod/Health
//   serves:  the page and a JSON stream over a WebSocket, stream_rate_hz (default 30)
// DDS listeners only copy the newest sample under one mutex; the sender thread takes a copy at
// each tick, builds the JSON and hands it to the server, whose clients drop frames they cannot
// take. Nothing the console does waits on a browser.
#include "client.hpp"
#include "console_config.hpp"
#include "console_core.hpp"
#include "hexapod/dds/service.hpp"
#include "server.hpp"

#include <map>
#include <memory>
#include <mutex>

namespace hexapod::console {

class Console {
 public:
  Console(dds::Node& node, const dds::ServiceContext& ctx, const ConsoleSettings& settings);
  ~Console();
  void run();
  void stop() { stop_.request(); }

 private:
  std::string hello(bool can_command) const;
  std::string onMessage(bool can_command, const std::string& text);
  std::optional<std::string> api(const std::string& name, const std::string& target) const;
  void writeUrlFile(const std::string& url) const;

  const dds::ServiceContext ctx_;
  const ConsoleSettings settings_;
  const std::string token_;
  dds::ServiceHealth health_;
  ctl::Client client_;
  dds::StopFlag stop_;

  mutable std::mutex m_;  // guards latest_, kinds_
  Latest latest_;
  std::map<std::uint64_t, msg::CommandKind> kinds_;  // the kind of each command sent

  std::unique_ptr<Server> server_;
  // Readers last: their callbacks use everything above.
  std::unique_ptr<dds::Reader<msg::PlatformState>> r_state_;
  std::unique_ptr<dds::Reader<msg::SensorLengths>> r_sensors_;
  std::unique_ptr<dds::Reader<msg::Setpoint>> r_setpoint_;
  std::unique_ptr<dds::Reader<msg::ActuatorCommand>> r_command_;
  std::unique_ptr<dds::Reader<msg::ActuatorFeedback>> r_feedback_;
  std::unique_ptr<dds::Reader<msg::SimTruth>> r_truth_;
  std::unique_ptr<dds::Reader<msg::HexapodStatus>> r_status_;
  std::unique_ptr<dds::Reader<msg::HexapodEvent>> r_event_;
  std::unique_ptr<dds::Reader<msg::CommandAck>> r_ack_;
  std::vector<std::unique_ptr<dds::Reader<msg::Health>>> r_health_;  // one per service
};

}  // namespace hexapod::console
