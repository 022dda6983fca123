#pragma once
// trajectory_planner: DDS wiring of hexapod::tcs::Planner (the TCS interface: commands,
// acks, status, events, tracking) and the setpoint stream at the control rate.
//   reads:   hexapod/HexapodCommand, hexapod/TrackTarget (command QoS, queued to the loop),
//            hexapod/PlatformState (latest: the estimate, stale after estimate_max_age_ms),
//            hexapod/SensorLengths (lockstep clock only), hexapod/Health of the controller
//            (FAULT, or none for controller_timeout_ms: a controller fault),
//            hexapod/TelescopeState (latest: elevation, structure temperature and exposing for
//            the look-up compensation; stale after telescope_timeout_s: the last is kept)
//   writes:  hexapod/Setpoint (loop QoS, every period: pose, sensor lengths and rates),
//            hexapod/CommandAck (command QoS), hexapod/HexapodStatus (status QoS, durable;
//            status_rate_hz and at once on a state change), hexapod/HexapodEvent (event QoS,
//            one per state change), hexapod/Health
// Planner clock: s since start + 1 (real time: wall clock; lockstep: sensor sample sequence x
// period); wall-clock ns in messages (deadlines, target times) map to it by their offset
// from now.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/tcs/planner_cycle.hpp"

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::services {

struct TrajectoryPlannerParams {
  tcs::PlannerConfig planner;
  double rate_hz = 1000;
  double status_rate_hz = 20;
  double estimate_max_age = 0.1;        // s, since its arrival (steady clock)
  double controller_timeout = 1.0;      // s, since the last Health arrived (steady clock)
  std::vector<std::string> commanders;  // DDS-Security: CNs that may command (tcs, operator)
  double telescope_timeout = 1.0;       // s, TelescopeState older than this: stale (status)
};

TrajectoryPlannerParams loadTrajectoryPlannerConfig(const dds::ServiceArgs& args,
                                                    dds::ServiceContext& ctx);

/// A sample and the certificate subject of the participant that wrote it ("CN=tcs,O=hexapod";
/// empty on plain DDS).
template <class T>
struct Identified {
  T sample;
  std::string identity;
};

/// The common name of a certificate subject in RFC 2253 form ("CN=tcs,O=hexapod" -> "tcs");
/// empty when it has none.
std::string commonName(const std::string& subject);

class TrajectoryPlanner {
 public:
  TrajectoryPlanner(dds::Node& node, const dds::ServiceContext& ctx,
                    const TrajectoryPlannerParams& params);
  void run();
  void stop();

 private:
  void tick(double t, const msg::SampleHeader& source);
  tcs::PlannerInputs inputs(double t);
  void publishAcks();
  void publishEvents();
  void publishStatus();
  double toPlanner(std::uint64_t wall_ns, double t_now, std::uint64_t wall_now) const;

  TrajectoryPlannerParams params_;
  dds::ClockMode clock_;
  dds::ServiceHealth health_;
  tcs::PlannerCycle cycle_;  // the per-period work, DDS-free
  dds::Mailbox<msg::PlatformState> state_box_;
  dds::Mailbox<msg::SensorLengths> sensor_box_;
  dds::Mailbox<msg::Health> controller_box_;
  dds::Mailbox<msg::TelescopeState> telescope_box_;
  std::uint64_t telescope_seen_ = 0;
  msg::TelescopeState telescope_;  // the last one taken (run() thread)
  bool telescope_stale_ = false;
  std::mutex in_mutex_;  // guards commands_, tracks_ (filled by DDS callbacks)
  // Each command with the authenticated identity of its writer (Identified).
  std::deque<Identified<msg::HexapodCommand>> commands_;
  std::deque<Identified<msg::TrackTarget>> tracks_;
  // What tick() takes from them (swapped, then cleared): a std::deque allocates when it is
  // constructed, so these live across ticks instead of being locals (run() thread only).
  std::deque<Identified<msg::HexapodCommand>> tick_commands_;
  std::deque<Identified<msg::TrackTarget>> tick_tracks_;
  // DDS-Security (issue 15): who wrote each command, by certificate (commandIdentity()).
  dds::Node& node_;
  /// Secure: the identity's CN is one of params_.commanders; plain DDS: always.
  bool mayCommand(const std::string& identity) const;
  /// Acks UNAUTHORIZED (and logs) a command whose writer may not command; true then.
  bool refuseUnauthorized(const Identified<msg::HexapodCommand>& c);
  std::string identityOfAck(const std::string& sender, std::uint64_t id) const;
  std::deque<std::pair<std::pair<std::string, std::uint64_t>, std::string>> identities_;
  std::unique_ptr<dds::Reader<msg::HexapodCommand>> cmd_in_;        // input
  std::unique_ptr<dds::Reader<msg::TrackTarget>> track_in_;         // input
  std::unique_ptr<dds::Reader<msg::PlatformState>> state_in_;       // input (latest)
  std::unique_ptr<dds::Reader<msg::SensorLengths>> sensor_in_;      // input (lockstep clock)
  std::unique_ptr<dds::Reader<msg::Health>> health_in_;             // input (controller state)
  std::unique_ptr<dds::Reader<msg::TelescopeState>> telescope_in_;  // input (latest)
  std::unique_ptr<dds::Writer<msg::Setpoint>> setpoint_out_;        // output
  std::unique_ptr<dds::Writer<msg::CommandAck>> ack_out_;           // output
  std::unique_ptr<dds::Writer<msg::HexapodStatus>> status_out_;     // output
  std::unique_ptr<dds::Writer<msg::HexapodEvent>> event_out_;       // output
  dds::StopFlag stop_;

  msg::Setpoint sp_;
  msg::HexapodStatus status_;
  msg::SampleHeader last_state_header_;
  std::uint64_t status_seq_ = 0, event_seq_ = 0, refused_samples_ = 0;
  std::chrono::steady_clock::time_point next_status_{};
};

}  // namespace hexapod::services
