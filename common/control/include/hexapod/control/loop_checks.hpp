#pragma once
// Checks of the loop's samples before anything uses them (issue 13): every Setpoint and every
// PlatformState at the controller, every SensorLengths at the state estimator. Plain values in
// (the services convert their messages), a verdict out that names the field, the channel and
// the value; a refused sample is counted and must not be applied. No DDS, no allocation.
// The limits and their margins are derived in docs/control.md, "Loop-sample checks".
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/geometry.hpp"

#include <cstddef>
#include <cstdint>

namespace hexapod::control {

enum class SampleFault : std::uint8_t {
  None = 0,
  OtherWriter,   ///< from a second writer while the current one is alive
  Duplicate,     ///< the sequence of the last accepted sample with other content
  OutOfOrder,    ///< older than the last accepted sample
  TooFarAhead,   ///< a sequence further ahead than the stream can have moved
  NotFinite,     ///< NaN or inf
  Quaternion,    ///< not a unit quaternion
  Length,        ///< a sensor length outside the sensors' stroke
  Workspace,     ///< the platform origin outside the workspace (+ margin)
  Rotation,      ///< the rotation from home beyond the workspace's (+ margin)
  Inconsistent,  ///< the lengths are not those of the pose (inverse kinematics)
  Rate,          ///< a sensor rate beyond the motion limit
  Jump,          ///< a length changed faster than the rate limit since the last sample
  Acceleration,  ///< the rate changed faster than the acceleration limit
};
const char* toString(SampleFault f) noexcept;

/// Why a sample was refused. `value` and `limit` in SI units of the field (m, m/s, m/s^2, rad,
/// count for sequences).
struct Verdict {
  SampleFault fault = SampleFault::None;
  int channel = -1;  ///< sensor 0..5, -1: not per channel (axis 0..2 for Workspace)
  double value = 0, limit = 0;
  bool ok() const noexcept { return fault == SampleFault::None; }
};
/// e.g. "rate of sensor 3 0.31 m/s (limit 0.05)" into `buf` (cut at `size`, terminated).
void describe(const Verdict& v, char* buf, std::size_t size) noexcept;

/// Where a sample came from: its sequence, its writer and its arrival on the receiver's
/// monotonic clock (never a stamp of the sender).
struct SampleMeta {
  std::uint64_t seq = 0;
  std::uint64_t writer = 0;     ///< an id of the DDS writer (0: unknown, one writer)
  std::int64_t arrival_ns = 0;  ///< steady clock of the receiver
};

/// The sequence and writer rule shared by every loop stream.
struct StreamParams {
  /// s: nothing accepted for this long and the stream starts afresh (any sequence, any
  /// writer): a restarted sender is taken back. Until then only the writer of the last
  /// accepted sample is heard.
  double resync_after = 5e-3;
  /// A sequence more than this ahead of the last accepted one (unless that was 0: no
  /// sequence) is refused (until resync).
  std::uint64_t max_ahead = 1000;
  /// The sequence may repeat (Setpoint: the planner stamps the sensor sample it was at, 0 in
  /// real time); else an equal sequence is a resend only with identical content.
  bool allow_repeat = false;
};

class StreamGate {
 public:
  explicit StreamGate(const StreamParams& p) : params_(p) {}
  /// `same_content`: the sample equals the last accepted one (a resend); only read when the
  /// sequence repeats. Ok, or why not.
  Verdict check(const SampleMeta& m, bool same_content) const noexcept;
  void accept(const SampleMeta& m) noexcept;
  /// The last accepted sample exists and is recent enough to judge continuity against.
  bool continuous(const SampleMeta& m) const noexcept;
  bool any() const noexcept { return any_; }
  const SampleMeta& last() const noexcept { return last_; }

 private:
  bool silent(std::int64_t now_ns) const noexcept;
  StreamParams params_;
  SampleMeta last_;
  bool any_ = false;
};

/// The pose envelope both the setpoint and the state must be in: the geometry's workspace box
/// (platform origin from home) widened by what a rotation about the pivot moves the origin,
/// plus margins.
struct PoseEnvelope {
  WorkspaceBox workspace;              ///< the geometry's (its home)
  double pivot_lever = 0;              ///< m, |pivot| in the platform frame
  double translation_margin = 1e-3;    ///< m
  double rotation_margin = 1e-3;       ///< rad
  double quaternion_tolerance = 1e-6;  ///< | |q| - 1 |
};
/// Finite, unit quaternion (w x y z), inside the envelope.
Verdict checkPose(const PoseEnvelope& e, const Eigen::Vector3d& position,
                  const Eigen::Vector4d& wxyz) noexcept;

// ------------------------------------------------------------------ Setpoint (controller)

struct SetpointLimits {
  double min_length = 0, max_length = 0;  ///< m, the sensors' stroke
  PoseEnvelope envelope;
  double max_rate = 0.05;          ///< m/s per sensor
  double max_acceleration = 0.25;  ///< m/s^2 per sensor, from consecutive setpoints
  double length_tolerance = 1e-6;  ///< m: |IK(pose) - lengths|, and slack of the jump check
  double period = 1e-3;            ///< s, the control period
  StreamParams stream{5e-3, 1000, true};
};
/// Throws std::invalid_argument naming the field.
void validate(const SetpointLimits& l);

struct SetpointSample {
  SampleMeta meta;
  bool enable = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion = Eigen::Vector4d(1, 0, 0, 0);  ///< w x y z
  Vector6d lengths = Vector6d::Zero(), rates = Vector6d::Zero();
};

class SetpointChecker {
 public:
  SetpointChecker(const LegSet& sensors, const SetpointLimits& l);  ///< validates (throws)
  /// Judges `s`; when ok it is accepted and becomes the reference of the next.
  Verdict check(const SetpointSample& s) noexcept;
  std::uint64_t accepted() const noexcept { return accepted_; }
  std::uint64_t refused() const noexcept { return refused_; }
  const Verdict& lastRefusal() const noexcept { return last_refusal_; }
  const SetpointLimits& limits() const noexcept { return limits_; }

 private:
  Verdict judge(const SetpointSample& s) const noexcept;
  LegSet sensors_;
  SetpointLimits limits_;
  StreamGate gate_;
  SetpointSample last_;
  std::uint64_t accepted_ = 0, refused_ = 0;
  Verdict last_refusal_;
};

// ------------------------------------------------------------- PlatformState (controller)

struct StateLimits {
  double min_length = 0, max_length = 0;  ///< m, the sensors' stroke
  double length_margin = 1e-4;            ///< m beyond it (encoder_io's range is the stroke)
  PoseEnvelope envelope;
  double max_rate = 0.05;     ///< m/s per sensor between accepted samples (encoder_io's limit)
  double consistency = 1e-5;  ///< m, |IK(pose) - lengths| (the estimator's residual limit 1e-6)
  double period = 1e-3;       ///< s, of the sensor sequence
  StreamParams stream{4e-3, 1000, false};
};
void validate(const StateLimits& l);

struct StateSample {
  SampleMeta meta;
  bool valid = false;  ///< the estimator's verdict: an invalid state is only sequence-checked
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion = Eigen::Vector4d(1, 0, 0, 0);
  Vector6d lengths = Vector6d::Zero();
};

/// What to do with a PlatformState.
enum class StateUse : std::uint8_t {
  Apply,    ///< new: run the law on it
  Resend,   ///< the last accepted sample again (lockstep re-send): answer, do not re-run
  Refused,  ///< counted, not applied
};

class StateChecker {
 public:
  StateChecker(const LegSet& sensors, const StateLimits& l);  ///< validates (throws)
  StateUse check(const StateSample& s) noexcept;
  std::uint64_t refused() const noexcept { return refused_; }
  const Verdict& lastRefusal() const noexcept { return last_refusal_; }

 private:
  Verdict judge(const StateSample& s) const noexcept;
  LegSet sensors_;
  StateLimits limits_;
  StreamGate gate_;
  StateSample last_;
  bool have_valid_ = false;
  SampleMeta last_valid_;
  Vector6d last_valid_lengths_ = Vector6d::Zero();
  std::uint64_t refused_ = 0;
  Verdict last_refusal_;
};

// -------------------------------------------------------- SensorLengths (state estimator)

struct LengthLimits {
  double min_length = 0, max_length = 0;  ///< m, the sensors' range (encoder_io's)
  double length_margin = 1e-4;            ///< m
  StreamParams stream{5e-3, 1000, false};
};
void validate(const LengthLimits& l);

struct LengthSample {
  SampleMeta meta;
  Vector6d lengths = Vector6d::Zero();
  std::uint8_t ok_mask = 0;  ///< bit n: channel n has status OK (only those are judged)
};

class LengthChecker {
 public:
  explicit LengthChecker(const LengthLimits& l);  ///< validates (throws)
  /// Apply (also for a lockstep re-send: solving it again gives the same pose) or Refused.
  StateUse check(const LengthSample& s) noexcept;
  std::uint64_t refused() const noexcept { return refused_; }
  const Verdict& lastRefusal() const noexcept { return last_refusal_; }

 private:
  LengthLimits limits_;
  StreamGate gate_;
  LengthSample last_;
  std::uint64_t refused_ = 0;
  Verdict last_refusal_;
};

}  // namespace hexapod::control
