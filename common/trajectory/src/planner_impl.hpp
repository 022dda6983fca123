#pragma once
// Planner internals shared by planner.cpp (commands, states), planner_track.cpp (tracking,
// step) and planner_config.cpp (validation, strings). Not installed.
#include "hexapod/trajectory/planner.hpp"
#include "hexapod/trajectory/scurve.hpp"

#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::trajectory {

/// A command the planner still owes a final ack.
struct CommandRef {
  std::uint64_t id = 0;
  std::string sender;
  CommandKind kind = CommandKind::Stop;
  bool active() const { return id != 0; }
};

std::string formatUser(const UserPose& u);  ///< "x 1.000 mm y ... rz 0.0000 deg"
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
/// Throws std::invalid_argument naming the bad field.
void validateConfig(const PlannerConfig& c);

struct Planner::Impl {
  explicit Impl(const PlannerConfig& c);

  // --- commands (planner.cpp)
  void command(const Command& c, double now);
  void enable(const Command& c);
  void disable(const Command& c);
  void move(const Command& c);
  void stop(const Command& c);
  void abort(const Command& c);
  void clearFault(const Command& c);
  void setPivot(const Command& c);
  void setLimits(const Command& c);
  void startTrack(const Command& c);

  // --- states and acks (planner.cpp)
  void ack(const CommandRef& r, AckResult res, const std::string& reason = {});
  void reject(const Command& c, const std::string& reason);
  void setState(PlannerState to, std::uint64_t cmd, const std::string& text);
  bool enabled() const;
  bool moving() const;  ///< Moving, Tracking or Stopping
  void endActive(AckResult res, const std::string& reason);
  void endSettling(const std::string& superseded_by);
  /// Controlled stop from the setpoint at `now`; `then_disable` ends in DISABLED.
  void startStop(bool then_disable, const std::string& why, std::uint64_t cmd);
  void finishStop();
  void enterFault(const std::string& fault);
  void holdAt(const Pose& p);
  bool inPosition() const;
  std::string positionError() const;

  // --- tracking and the control period (planner_track.cpp)
  SetpointOut step(const PlannerInputs& in);
  std::string track(const TrackSample& s, double now);
  std::string pushSample(const TrackSample& s, double now);
  void trackStep();
  PoseSample trackingSample(double t) const;
  Pose trackingPose(double t) const;
  void startCapture(const TrackPoint& p);
  void endTrack(AckResult res, const std::string& reason);

  Status status() const;

  PlannerConfig cfg;
  PathChecker checker;
  UserFrame frame;
  ActiveLimits limits;
  PlannerState state = PlannerState::Disabled;

  double now = 0;          // planner clock of the last step / command
  PoseSample current;      // the last setpoint
  Pose target;             // where the current command ends (the held pose when idle)
  UserPose target_user;
  std::shared_ptr<const Motion> motion;  // Moving / Stopping
  double motion_t0 = 0;

  CommandRef active;          // the move / track being executed
  CommandRef settling;        // move whose profile ended, waiting to come in position
  double settle_deadline = 0;
  std::vector<CommandRef> stop_waiters;  // STOP / DISABLE waiting for the stop to end
  bool disable_after_stop = false;
  AckResult stop_end_result = AckResult::Completed;  // for `active` (a track) at the stop end
  std::string stop_end_reason;

  // Tracking
  enum class TrackPhase { Waiting, Capture, Follow };
  TrackInterpolator stream;
  std::uint64_t track_id = 0;
  TrackPhase phase = TrackPhase::Waiting;
  double track_start = 0;
  Pose capture_from;
  ScurveProfile capture;
  double capture_t0 = 0;
  std::deque<TrackSample> early;  // samples of streams not (yet) commanded: TRACK may arrive later

  // Inputs of the last step
  std::optional<Pose> estimate;
  double last_estimate_time = 0;
  double enabled_at = 0;
  bool controller_fault = false;
  std::string controller_text;

  std::vector<std::string> faults;
  std::vector<Ack> acks;
  std::vector<Event> events;
  std::deque<std::pair<std::string, std::uint64_t>> recent_ids;  // duplicate detection
};

}  // namespace hexapod::trajectory
