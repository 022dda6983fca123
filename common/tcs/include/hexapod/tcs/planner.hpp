#pragma once
// The TCS state machine, without DDS: commands in, acknowledgements, setpoints, status and
// events out, over the path math of hexapod::trajectory (moves, blends, stops, stream
// interpolation, the path check). trajectory_planner (services/) wires it to topics;
// hexapod-bench trajectory runs it in lockstep against the simulated plant.
//
// Time is the planner's clock in seconds (wall clock or simulated time); the caller converts
// message timestamps to it. One step() per control period.
//
// States: DISABLED (setpoint follows the estimate, enable false) -ENABLE-> ENABLED_IDLE
// (holding) -move-> MOVING -profile ends-> ENABLED_IDLE (the ack completes once in position);
// -TRACK-> TRACKING (fades from the held pose into the stream, follows it); STOP / DISABLE /
// end of a stream -> STOPPING (makeStop) -> ENABLED_IDLE or DISABLED. ABORT: enable false at
// once, state DISABLED (an operator action, not a fault: re-enable needs no CLEAR_FAULT).
// A lost estimate or a controller fault while enabled: FAULT (enable false) until CLEAR_FAULT.
// A stream ends under control when no sample arrives within the extrapolation bound: the stop
// starts from the extrapolated motion, so the setpoint never halts abruptly.
#include "hexapod/tcs/compensation.hpp"
#include "hexapod/trajectory/motion.hpp"
#include "hexapod/trajectory/path_check.hpp"
#include "hexapod/trajectory/tracker.hpp"
#include "hexapod/trajectory/user_frame.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::tcs {

enum class PlannerState { Disabled, EnabledIdle, Moving, Tracking, Stopping, Fault };
const char* toString(PlannerState s);

/// The active limits: profile limits of every motion and the user's workspace.
struct ActiveLimits {
  trajectory::MoveLimits motion;
  trajectory::WorkspaceLimits workspace;
};

enum class CommandKind {
  Enable,
  Disable,
  MoveAbsolute,
  MoveRelative,
  Home,
  Stop,
  Abort,
  ClearFault,
  SetPivot,
  SetLimits,
  Track,
  /// Switch the look-up compensation on / off (Command::compensation_on): moves nothing,
  /// COMPLETED at once (REJECTED without PlannerConfig::compensation); the switch takes effect
  /// at the next demand. Not one of the IDL's kinds (a HexapodCommand with its
  /// `compensation` field set), hence a value of its own.
  SetCompensation = 100
};
const char* toString(CommandKind k);

struct Command {
  std::uint64_t id = 0;  ///< > 0
  std::string sender;    ///< not empty
  CommandKind kind = CommandKind::Stop;
  double valid_until = 0;                           ///< s, planner clock; <= 0: no deadline
  trajectory::UserPose target;                      ///< MoveAbsolute / MoveRelative
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< SetPivot, platform frame
  /// SetLimits: a field <= 0 (or a zero vector component) keeps the active value.
  ActiveLimits limits{trajectory::MoveLimits{{0, 0, 0}, {0, 0, 0}}, trajectory::WorkspaceLimits{}};
  std::uint64_t track_id = 0;    ///< Track
  bool compensation_on = false;  ///< SetCompensation
};

enum class AckResult { Accepted, InProgress, Completed, Rejected, Failed };
const char* toString(AckResult r);

/// What an accepted command will do: the remaining profile of the motion it started (or
/// joined, for a STOP during a stop) and the straight-line way from the setpoint to its goal.
/// All 0 for a command that does not move; a track stream is open-ended (duration 0).
struct MotionPlan {
  double duration = 0;  ///< s
  double distance = 0;  ///< m, the pivot's translation
  double rotation = 0;  ///< rad, the rotation angle about the pivot
};

struct Ack {
  std::uint64_t command_id = 0;
  std::string sender;
  AckResult result = AckResult::Rejected;
  std::string reason;  ///< for Rejected / Failed: what to do about it, naming the limit
  MotionPlan plan;     ///< Accepted only
};

struct TrackSample {
  std::uint64_t track_id = 0;
  std::uint64_t seq = 0;
  double time = 0;  ///< s, planner clock: when the platform should be at `pose`
  trajectory::UserPose pose;
};

struct Event {
  PlannerState from = PlannerState::Disabled, to = PlannerState::Disabled;
  std::uint64_t command_id = 0;
  std::string text;
  double time = 0;
};

/// What the planner knows of the rest of the system at a step.
/// What the TCS says about the telescope (TelescopeState), for the compensation.
struct TelescopeInput {
  double elevation = 1.5707963267948966;  ///< rad
  double temperature = 293.15;            ///< K, the compensation's temperature
  bool exposing = false;                  ///< the camera exposes: hold the compensation
};

struct PlannerInputs {
  double time = 0;                ///< s, planner clock
  std::optional<Pose> estimate;   ///< valid, fresh estimated platform pose; nullopt otherwise
  bool controller_fault = false;  ///< the controller is in FAULT (or gone)
  std::string controller_text;    ///< its reason
  /// Planner-clock time the controller made that report (its Health publish time); nullopt:
  /// the report is current (e.g. "no Health for 1 s"). A FAULT reported before the planner's
  /// last enable says nothing about the controller since that enable (the enable edge clears
  /// its latch; its ENABLED report can be late when a Health sample must be repaired).
  std::optional<double> controller_report_time;
  /// s since the newest PlatformState arrived, on the receiver's monotonic clock (INFINITY:
  /// none yet); nullopt: not judged (lockstep, where the sample clock paces the planner).
  /// Read by the lost-tracker rule (PlannerConfig::lost_tracker_age).
  std::optional<double> estimate_age;
  /// The latest TelescopeState (nullopt: none this period; the last one received is kept).
  std::optional<TelescopeInput> telescope;
};

struct SetpointOut {
  bool enable = false;            ///< false: the controller must hold (safe state)
  trajectory::PoseSample sample;  ///< pose, velocity, acceleration (base frame)
  bool in_motion = false;
  std::uint64_t command_id = 0;  ///< the move / track being executed (0: none)
};

struct Status {
  PlannerState state = PlannerState::Disabled;
  bool in_position = false;
  double tolerance_translation = 0, tolerance_rotation = 0;  ///< m, rad
  trajectory::UserPose target, commanded, estimated;
  bool estimate_valid = false;
  Pose commanded_base, estimated_base;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  ActiveLimits limits;
  std::uint64_t active_command_id = 0;
  std::string active_sender;
  std::vector<std::string> faults;
  /// The look-up compensation: configured, switched on, held this period (exposing or a
  /// switch waiting for a command), and the offset applied ([x y z m; rx ry rz rad], user
  /// frame). target / commanded / estimated above are of the demand, without it; the setpoint
  /// sent is commanded + compensation.
  bool compensation_configured = false, compensation_enabled = false;
  bool compensation_frozen = false;
  bool compensation_catching_up = false;  ///< blending from a held value to the model
  Vector6d compensation = Vector6d::Zero();
};

enum class OnNewMove { Blend, Reject };

/// s of planner time the lost-tracker condition must last (several steps): after a stall of
/// the planner's own process its loop can run once before the reader thread has taken the
/// samples that queued meanwhile; one stale step alone is not a lost tracker.
inline constexpr double kLostTrackerConfirm = 5e-3;

struct PlannerConfig {
  HexapodGeometry geometry;
  ActiveLimits hard_limits;     ///< SetLimits may not exceed these
  ActiveLimits initial_limits;  ///< active after start-up (within hard_limits)
  double max_sensor_condition = 1e3;
  OnNewMove on_new_move = OnNewMove::Blend;
  trajectory::TrackConfig tracking;
  double in_position_translation = 1e-6;  ///< m
  double in_position_rotation = 1e-6;     ///< rad
  double estimate_timeout = 0.1;          ///< s without a valid estimate while enabled: fault
  /// s: in motion (moving, stopping, tracking), a PlatformState older than this
  /// (PlannerInputs::estimate_age) on every step for kLostTrackerConfirm of planner time means
  /// the tracker is lost (the network, or its estimator): FAULT at once, the plan stops and the
  /// setpoint lets go (enable false), so that nothing runs on while the tracker holds, and a
  /// healed link brings a disable, not a setpoint far ahead (docs/faults.md).
  double lost_tracker_age = 0.035;
  /// s after a move's profile ends within which the estimate must come in position, else
  /// the move fails (the platform holds the goal).
  double settle_timeout = 5.0;
  /// s after ENABLE during which a controller fault is not yet believed: the controller
  /// clears its latched fault on the enable edge, which it sees a few periods later.
  double controller_grace = 0.05;
  /// Look-up compensation (docs/precision.md): when set, the planner works in demand space
  /// and adds the applied offset (user frame) to every setpoint, subtracting it from the
  /// estimate it reads, so holds, moves, in-position and tracking are all of the demand.
  /// Updated from PlannerInputs::telescope (nothing is applied before the first one).
  std::optional<CompensationParams> compensation;
};

class Planner {
 public:
  /// Throws std::invalid_argument naming the bad field (limits <= 0, initial over hard...).
  explicit Planner(const PlannerConfig& config);
  Planner(const Planner&) = delete;  // the state lives in one Impl
  Planner& operator=(const Planner&) = delete;
  Planner(Planner&&) = default;
  Planner& operator=(Planner&&) = default;

  /// Handles a command received at `now`: appends its acks (and events); a rejected command
  /// changes nothing. Never throws on any command content.
  void command(const Command& c, double now);
  /// A sample of a tracking stream; ignored unless it belongs to the active track (returns
  /// "" or why it was refused).
  std::string track(const TrackSample& s, double now);
  /// Switches the compensation on / off; it takes effect at the next demand: a move or track
  /// command, or a sample of the active track stream (until then the applied offset is held:
  /// switching does not move the hexapod). No-op without PlannerConfig::compensation. A
  /// compensation whose first TelescopeState arrives while the planner is enabled starts held
  /// at zero the same way (no step under a holding hexapod).
  void setCompensationEnabled(bool on);
  /// One control period: advances the active motion, checks faults, completes commands.
  SetpointOut step(const PlannerInputs& in);

  Status status() const;
  PlannerState state() const { return state_; }
  /// Acks and events produced since the last call (in order).
  std::vector<Ack> takeAcks();
  std::vector<Event> takeEvents();

 private:
  struct Impl;
  PlannerConfig config_;
  PlannerState state_ = PlannerState::Disabled;
  std::shared_ptr<Impl> impl_;
};

}  // namespace hexapod::tcs
