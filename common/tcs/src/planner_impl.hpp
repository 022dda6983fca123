#pragma once
// Planner internals, not installed. The state is a few pieces, each with one job:
//   CommandLog  admission of a command (id, sender, duplicates, deadline), acks and events out
//   Setpoint    the last setpoint, the pose it heads to and the motion producing it
//   OwedAcks    the commands still owed a final ack, and how the stop in progress ends them
//   TrackState  the stream being tracked: interpolator, fade-in, samples not yet commanded
//   Observed    what the last step said about the rest of the system
// The Impl ties them to the state machine; its functions are split by what they do:
//   planner.cpp           the public face, states and transitions
//   planner_commands.cpp  one handler per command kind
//   planner_step.cpp      the control period (the setpoint generator) and status
//   planner_track.cpp     tracking a time-tagged stream
//   planner_config.cpp    configuration checks and names
//   command_log.cpp       CommandLog
#include "hexapod/tcs/planner.hpp"
#include "hexapod/trajectory/scurve.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::tcs {

// The path math is the vocabulary of every internal file.
using namespace hexapod::trajectory;

/// A command the planner still owes a final ack.
struct CommandRef {
  std::uint64_t id = 0;
  std::string sender;
  CommandKind kind = CommandKind::Stop;
  bool active() const { return id != 0; }
};

std::string formatUser(const UserPose& u);  ///< "x 1.000 mm y ... rz 0.0000 deg"
/// Throws std::invalid_argument naming the bad field.
void validateConfig(const PlannerConfig& c);

/// The planner's correspondence: what it refuses before looking at a command's kind, and the
/// acks and events it produced since they were last taken.
class CommandLog {
 public:
  /// Why `c`, received at `now`, is refused whatever its kind ("" if it is not). A command
  /// with a valid id and sender is remembered for duplicate detection (the last 256).
  std::string admit(const Command& c, double now);
  void ack(const CommandRef& r, AckResult res, const std::string& reason = {});
  void accept(const CommandRef& r, const MotionPlan& plan);
  /// Rejects with "<KIND> rejected: <reason>".
  void reject(const Command& c, const std::string& reason);
  void event(PlannerState from, PlannerState to, std::uint64_t cmd, const std::string& text,
             double now);
  std::vector<Ack> takeAcks();
  std::vector<Event> takeEvents();

 private:
  std::vector<Ack> acks_;
  std::vector<Event> events_;
  std::deque<std::pair<std::string, std::uint64_t>> recent_ids_;
};

struct Setpoint {
  PoseSample current;  // the last setpoint
  Pose target;         // where the current command ends (the held pose when idle)
  UserPose target_user;
  std::shared_ptr<const Motion> motion;  // Moving / Stopping
  double motion_t0 = 0;

  /// At rest at `p`: no motion, target and setpoint there.
  void holdAt(const Pose& p, const UserFrame& frame);
};

struct OwedAcks {
  CommandRef active;    // the move / track being executed
  CommandRef settling;  // move whose profile ended, waiting to come in position
  double settle_deadline = 0;
  std::vector<CommandRef> stop_waiters;  // STOP / DISABLE waiting for the stop to end
  bool disable_after_stop = false;
  AckResult stop_end_result = AckResult::Completed;  // for `active` (a track) at the stop end
  std::string stop_end_reason;
};

struct TrackState {
  enum class Phase { Waiting, Capture, Follow };
  TrackInterpolator stream;
  std::uint64_t id = 0;
  Phase phase = Phase::Waiting;
  double start = 0;
  Pose capture_from;
  ScurveProfile capture;
  double capture_t0 = 0;
  std::deque<TrackSample> early;  // samples of streams not (yet) commanded: TRACK may arrive later

  /// The tracking pose at `t` (the fade from capture_from into the stream, then the stream).
  Pose pose(double t, const UserFrame& frame) const;
  /// The setpoint at `t`, its velocity and acceleration by finite differences; `held` while
  /// Waiting.
  PoseSample sample(double t, const UserFrame& frame, const Pose& held,
                    double max_extrapolation) const;
};

struct Observed {
  std::optional<Pose> estimate;
  double last_estimate_time = 0;
  double lost_since = NAN;  ///< planner time the lost-tracker condition began (NAN: not lost)
  double enabled_at = 0;
  bool controller_fault = false;
  std::string controller_text;
};

struct Planner::Impl {
  explicit Impl(const PlannerConfig& c);

  // --- commands (planner_commands.cpp)
  void command(const Command& c, double t);
  void enable(const Command& c);
  void disable(const Command& c);
  void move(const Command& c);
  void stop(const Command& c);
  /// ACCEPTED for a STOP / DISABLE whose controlled stop is under way, with the stop's plan.
  void acceptStop(const CommandRef& r);
  void abort(const Command& c);
  void clearFault(const Command& c);
  void setPivot(const Command& c);
  void setLimits(const Command& c);
  void startTrack(const Command& c);

  // --- states and transitions (planner.cpp)
  void ack(const CommandRef& r, AckResult res, const std::string& reason = {}) {
    log.ack(r, res, reason);
  }
  /// What is left of `m`, `elapsed` s after it started: its profile and the straight line from
  /// the setpoint then to its goal.
  MotionPlan planOf(const Motion& m, double elapsed) const;
  void reject(const Command& c, const std::string& reason) { log.reject(c, reason); }
  void setState(PlannerState to, std::uint64_t cmd, const std::string& text);
  bool enabled() const;
  bool moving() const;  ///< Moving, Tracking or Stopping
  void endActive(AckResult res, const std::string& reason);
  void endSettling(const std::string& superseded_by);
  /// Controlled stop from the setpoint at `now`; `then_disable` ends in DISABLED.
  void startStop(bool then_disable, const std::string& why, std::uint64_t cmd);
  void finishStop();
  void enterFault(const std::string& fault);
  void holdAt(const Pose& p) { sp.holdAt(p, frame); }
  bool inPosition() const;
  std::string positionError() const;

  // --- the control period (planner_step.cpp)
  SetpointOut step(const PlannerInputs& in);
  Status status() const;

  // --- tracking (planner_track.cpp)
  std::string track(const TrackSample& s, double t);
  std::string pushSample(const TrackSample& s, double t);
  void trackStep();
  PoseSample trackingSample(double t) const;
  void startCapture(const TrackPoint& p);
  void endTrack(AckResult res, const std::string& reason);

  PlannerConfig cfg;
  PathChecker checker;
  UserFrame frame;
  ActiveLimits limits;
  PlannerState state = PlannerState::Disabled;
  double now = 0;  // planner clock of the last step / command

  CommandLog log;
  Setpoint sp;
  OwedAcks owed;
  TrackState tracking;
  Observed seen;  // inputs of the last step
  std::vector<std::string> faults;
  // The look-up compensation (PlannerConfig::compensation): the last TelescopeState.
  std::optional<Compensation> comp;
  std::optional<TelescopeInput> telescope;
  /// Demand space <-> platform space: the user-frame offset added / taken off.
  Pose compensate(const Pose& p, double sign) const;
};

}  // namespace hexapod::tcs
