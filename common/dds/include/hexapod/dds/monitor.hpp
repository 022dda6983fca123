#pragma once
// A participant-side observer of the running system (tools and tests): latest sample of each
// loop topic, Health per service, command acks, and the loop timing statistics
// (sensor sample -> actuator command latency, raw one-hop latency).
#include "hexapod/dds/node.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <thread>
#include <vector>

namespace hexapod::dds {

struct LatencySummary {
  std::size_t count = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};
/// Percentiles (nearest rank) of latencies given in us.
LatencySummary summarize(std::vector<double> v);

struct LoopStats {
  std::uint64_t cycles = 0;    ///< sensor samples seen in the window
  std::uint64_t commands = 0;  ///< actuator commands seen in the window
  std::uint64_t in_time = 0;   ///< commands received within one period of their sensor sample
  LatencySummary latency;      ///< sensor sample (source time) -> actuator command received
  LatencySummary raw_hop;      ///< SensorLengths publish -> received here (one Fast DDS hop)
  double window_s = 0;
  double loop_rate_hz = 0;  ///< sensor samples per second
};

/// One received actuator command (kept when recording is on).
struct CommandRecord {
  std::uint64_t recv_ns = 0, publish_ns = 0, source_ns = 0, source_seq = 0;
  bool force_mode = false;
  std::uint32_t fault_code = 0;
};

class Monitor {
 public:
  /// period: control period (in-time threshold). Subscribes to every loop topic.
  Monitor(Node& node, std::chrono::nanoseconds period = std::chrono::milliseconds(1));
  ~Monitor();

  /// Restarts the statistics window (latency samples, counters).
  void resetStats();
  LoopStats loopStats() const;
  /// Keep every ActuatorCommand received from now on (for fault timing).
  void recordCommands(bool on);
  std::vector<CommandRecord> commands() const;

  std::optional<msg::SensorLengths> sensors() const;
  std::optional<msg::PlatformState> state() const;
  std::optional<msg::Setpoint> setpoint() const;
  std::optional<msg::ActuatorCommand> command() const;
  std::optional<msg::SimTruth> truth() const;
  std::map<std::string, msg::Health> health() const;
  /// Last PlatformState receive time (wall ns), 0 if none.
  std::uint64_t lastStateRecvNs() const;

  /// Publishes a HexapodCommand (id and sender filled in) and returns its id.
  std::uint64_t send(msg::HexapodCommand cmd);
  /// Waits for an ack of `id` whose result is one of `results`; false on timeout.
  bool waitAck(std::uint64_t id, std::initializer_list<msg::AckResult> results,
               std::chrono::milliseconds timeout, msg::CommandAck* out = nullptr);
  /// Waits until `pred()` holds (checked every ms); false on timeout.
  template <class P>
  static bool waitUntil(P pred, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!pred()) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
  /// Waits until every named service publishes Health and the loop topics are flowing.
  bool waitReady(const std::vector<std::string>& services, std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::dds
