#pragma once
// hexapodctl's side of the TCS interface: one participant, a HexapodCommand and a TrackTarget
// writer, readers for this sender's CommandAcks, HexapodStatus and HexapodEvent.
#include "hexapod/dds/node.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace hexapod::ctl {

class Client {
 public:
  /// What the client creates up front: the TCS interface's endpoints (commands, tracks, their
  /// acks, status, events), or nothing (`hexapodctl fault`: sendFault() makes its own writer, so
  /// the fault injectors' identity, which may not command, can run it).
  enum class Endpoints { Tcs, FaultOnly };
  /// Throws dds::DdsError (bad profile file, participant or endpoint not created).
  /// `security`: DDS-Security identity (empty: plain DDS).
  Client(int domain, const std::string& profile_file, std::string sender,
         std::optional<security::IdentityFiles> security = std::nullopt,
         Endpoints endpoints = Endpoints::Tcs);
  /// On a participant of the caller's (hexapod-console: one participant for everything); `node`
  /// must outlive the client.
  Client(dds::Node& node, std::string sender);

  /// Waits until the planner's command reader and ack writer have matched ours. False on
  /// timeout (no trajectory_planner on this domain).
  bool waitPlanner(std::chrono::steady_clock::time_point deadline);
  /// Waits for a TrackTarget reader (the planner) to match the track writer.
  bool waitTrackReader(std::chrono::steady_clock::time_point deadline);

  /// `hexapodctl fault`: creates a SimFault writer (its own publisher, so that the sample's
  /// acknowledgement can be awaited), waits for hexapod_sim's reader to match, writes `f` and
  /// waits until that reader has acknowledged it. NoReader: nobody reads hexapod/sim/Fault by
  /// `deadline`; NotAcknowledged: matched but no acknowledgement by then.
  enum class FaultResult { Delivered, NoReader, NotAcknowledged };
  FaultResult sendFault(msg::SimFault& f, std::chrono::steady_clock::time_point deadline);

  /// Fills command_id (unique: wall-clock ns), sender and send_time_ns; writes it; returns the id.
  std::uint64_t send(msg::HexapodCommand& c);
  void sendTrack(msg::TrackTarget& t);
  /// `hexapodctl telescope play`: writes a TelescopeState (the writer is created at the first
  /// call, telescope QoS). telescopeReaders(): how many readers it has matched (0 before).
  void sendTelescope(msg::TelescopeState& s);
  std::size_t telescopeReaders();
  /// `telescope play --clock sim`: the simulator's time (hexapod/sim/SensorReadings
  /// sim_time_ns), s; nullopt before the first reading (the reader is created at the first
  /// call).
  std::optional<double> simTime();
  const std::string& sender() const { return sender_; }

  /// The next acknowledgement of command `id` (in arrival order), or nullopt at `deadline`.
  std::optional<msg::CommandAck> nextAck(std::uint64_t id,
                                         std::chrono::steady_clock::time_point deadline);
  /// The newest status sample (drops older ones not yet taken), or nullopt at `deadline`.
  std::optional<msg::HexapodStatus> latestStatus(std::chrono::steady_clock::time_point deadline);
  /// The next status sample not yet taken, or nullopt at `deadline`.
  std::optional<msg::HexapodStatus> nextStatus(std::chrono::steady_clock::time_point deadline);
  /// Events not yet taken.
  std::deque<msg::HexapodEvent> takeEvents();
  /// Wakes every wait (Ctrl-C).
  void interrupt();
  bool interrupted() const;

 private:
  void createEndpoints();

  std::string sender_;
  std::unique_ptr<dds::Node> owned_node_;  // the first constructor's
  dds::Node& node_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool interrupted_ = false;
  std::deque<msg::CommandAck> acks_;
  std::deque<msg::HexapodStatus> statuses_;
  std::deque<msg::HexapodEvent> events_;
  std::unique_ptr<dds::Writer<msg::HexapodCommand>> cmd_out_;
  std::unique_ptr<dds::Writer<msg::TrackTarget>> track_out_;
  std::unique_ptr<dds::Reader<msg::CommandAck>> ack_in_;
  std::unique_ptr<dds::Reader<msg::HexapodStatus>> status_in_;
  std::unique_ptr<dds::Reader<msg::HexapodEvent>> event_in_;
  // Deleted before the node (declared after it); the node's participant deletes its publisher.
  dds::fdds::Publisher* fault_pub_ = nullptr;
  std::unique_ptr<dds::Writer<msg::SimFault>> fault_out_;
  std::unique_ptr<dds::Writer<msg::TelescopeState>> telescope_out_;
  std::atomic<std::int64_t> sim_time_ns_{-1};
  std::unique_ptr<dds::Reader<msg::SimSensorReadings>> sim_in_;
};

/// deploy/qos/single_host.xml next to the build tree the executable runs from, else the
/// source tree's (or $HEXAPOD_DEPLOY_DIR's).
std::string defaultProfile();

}  // namespace hexapod::ctl
