#pragma once
// trajectory_planner: point-to-point moves (hexapod::trajectory::PointToPointMove, jerk-
// limited, translation of the pivot on a straight line + rotation about it) and the
// setpoint stream at the control rate. Simple command input for now (HexapodCommand); the TCS
// interface of issue 4 replaces it.
//   reads:   hexapod/HexapodCommand (command QoS), hexapod/PlatformState (latest: start pose
//            on enable), hexapod/SensorLengths (lockstep clock only), hexapod/Health of the
//            controller (a fault disables the planner)
//   writes:  hexapod/Setpoint (loop QoS, every period), hexapod/CommandAck, hexapod/Health
// Every command is acknowledged: ACCEPTED then COMPLETED for moves, COMPLETED for enable /
// disable / stop, REJECTED with a reason (not enabled, busy, outside the workspace...).
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/trajectory/move.hpp"

#include <deque>
#include <memory>
#include <mutex>
#include <optional>

namespace hexapod::services {

struct TrajectoryPlannerParams {
  HexapodGeometry geometry;
  double rate_hz = 1000;
  trajectory::MoveLimits limits;
  double max_translation_m = 0.2, max_rotation_rad = 0.17;
};

TrajectoryPlannerParams loadTrajectoryPlannerConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

class TrajectoryPlanner {
 public:
  TrajectoryPlanner(dds::Node& node, const dds::ServiceContext& ctx, const TrajectoryPlannerParams& params);
  void run();
  void stop();

 private:
  void tick(double t, const msg::SampleHeader& source);
  void handle(const msg::HexapodCommand& c, double t);
  void ack(const msg::HexapodCommand& c, msg::AckResult r, const std::string& reason = {});
  std::optional<Pose> estimatedPose() const;
  bool startMove(const msg::HexapodCommand& c, const Pose& goal, double t, std::string& why);

  TrajectoryPlannerParams params_;
  dds::ClockMode clock_;
  dds::ServiceHealth health_;
  dds::Mailbox<msg::PlatformState> state_box_;
  dds::Mailbox<msg::SensorLengths> sensor_box_;
  dds::Mailbox<msg::Health> controller_box_;
  std::mutex cmd_mutex_;
  std::deque<msg::HexapodCommand> commands_;
  std::unique_ptr<dds::Reader<msg::HexapodCommand>> cmd_in_;           // input
  std::unique_ptr<dds::Reader<msg::PlatformState>> state_in_;       // input (latest)
  std::unique_ptr<dds::Reader<msg::SensorLengths>> sensor_in_;      // input (lockstep clock)
  std::unique_ptr<dds::Reader<msg::Health>> health_in_;             // input (controller state)
  std::unique_ptr<dds::Writer<msg::Setpoint>> setpoint_out_;        // output
  std::unique_ptr<dds::Writer<msg::CommandAck>> ack_out_;           // output
  dds::StopFlag stop_;

  bool enabled_ = false;
  Pose target_;                                   // current setpoint pose (hold)
  std::optional<trajectory::PointToPointMove> move_;
  double move_t0_ = 0;
  msg::HexapodCommand move_cmd_;
  std::uint64_t move_id_ = 0;
  std::uint64_t ticks_since_enable_ = 0;
  msg::Setpoint sp_;
};

}  // namespace hexapod::services
