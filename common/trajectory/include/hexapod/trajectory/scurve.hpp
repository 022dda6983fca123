#pragma once
// Jerk-limited (S-curve, seven-segment) rest-to-rest profile of a scalar over a distance.
#include <array>

namespace hexapod::trajectory {

struct Limits {
  double velocity = 0;      ///< > 0
  double acceleration = 0;  ///< > 0
  double jerk = 0;          ///< > 0
};

struct ScalarSample {
  double position = 0, velocity = 0, acceleration = 0, jerk = 0;
};

/// Rest to rest over `distance` >= 0 in minimum time under the limits: jerk +J, 0, -J during
/// acceleration, an optional cruise, the mirror image during deceleration. Segments whose
/// limit cannot be reached are shortened (the peak velocity / acceleration then stay below).
class ScurveProfile {
 public:
  ScurveProfile() = default;
  /// Throws std::invalid_argument for a negative / non-finite distance or limits <= 0.
  ScurveProfile(double distance, const Limits& limits);

  double duration() const { return 2 * ta_ + tv_; }
  double distance() const { return distance_; }
  double peakVelocity() const { return v_peak_; }
  double peakAcceleration() const { return a_peak_; }
  /// t is clamped to [0, duration()]; position is exactly 0 at t <= 0 and exactly distance
  /// at t >= duration().
  ScalarSample sample(double t) const;

 private:
  ScalarSample accelerationPhase(double t) const;  // 0 <= t <= ta_ + tv_

  double distance_ = 0;
  double jerk_ = 0;
  double tj_ = 0;  // jerk segment
  double ta_ = 0;  // whole acceleration phase (2 tj + constant-acceleration time)
  double tv_ = 0;  // cruise
  double v_peak_ = 0, a_peak_ = 0;
};

/// Jerk-limited stop of a scalar from a moving state (v0, a0) to rest (v = a = 0) in
/// minimum time: jerk towards a peak deceleration (at most the acceleration limit), an
/// optional constant-deceleration segment, jerk back to zero. If v0 with a0 would overshoot
/// zero velocity even with the acceleration ramped straight to 0 (a0 decelerating hard at a
/// low speed), the mirror image is used: the scalar comes back a little, still jerk-limited.
/// A state already over the limits (a0 above the acceleration limit) is brought back at
/// once at full jerk. The velocity limit is not used: a stop only slows down, except by
/// a0^2 / 2J when it starts while still accelerating.
class ScalarStop {
 public:
  ScalarStop() = default;
  /// Throws std::invalid_argument for non-finite v0 / a0 or limits <= 0.
  ScalarStop(double v0, double a0, const Limits& limits);

  double duration() const { return t_[0] + t_[1] + t_[2]; }
  /// Position travelled from the start of the stop to rest.
  double distance() const { return distance_; }
  /// t is clamped to [0, duration()]; position 0 at t <= 0, exactly distance() with v = a = 0
  /// at t >= duration().
  ScalarSample sample(double t) const;

 private:
  double v0_ = 0, a0_ = 0;
  double t_[3] = {0, 0, 0};     // segment durations
  double jerk_[3] = {0, 0, 0};  // jerk of each segment
  double distance_ = 0;
};

}  // namespace hexapod::trajectory
