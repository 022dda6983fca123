#pragma once
// The controller's view of the telescope's elevation (TelescopeState, 10-20 Hz) at 1 kHz:
// between samples it extrapolates linearly at the measured rate (up to a horizon), the output
// never moves faster than a rate limit (so the gravity feed-forward ramps smoothly, never
// steps), and when the stream stops it holds the last sample's value and says so (stale()).
// Until the first sample it is the configured start-up elevation. Allocation-free.
#include "hexapod/kinematics/statics.hpp"

namespace hexapod::control {

struct TelescopeFollowerParams {
  double initial_elevation = 1.5707963267948966;  ///< rad, used until the first sample
  double stale_after = 0.5;         ///< s since the last sample: hold its value, stale()
  double max_extrapolation = 0.15;  ///< s, horizon of the linear extrapolation
  double max_rate = 0.2;            ///< rad/s, limit on the output's rate (the ramp)
  double g0 = 9.80665;              ///< m/s^2
};

/// Throws std::invalid_argument naming the field.
void validate(const TelescopeFollowerParams& p);

class TelescopeFollower {
 public:
  explicit TelescopeFollower(const TelescopeFollowerParams& p);

  /// One TelescopeState sample: elevation (rad) at its source time `stamp` (s, the clock of
  /// update()). Non-finite values and stamps older than the last are ignored; a second sample
  /// with the last one's stamp replaces its value (two arrivals in one tick of a coarse clock,
  /// e.g. the simulated one: the newer counts, as a latest-value mailbox would have it).
  void onSample(double elevation, double stamp) noexcept;
  /// The elevation to use at `now` (s, non-decreasing); returns it.
  double update(double now) noexcept;

  double elevation() const noexcept { return output_; }
  Eigen::Vector3d gravity() const noexcept { return gravityAtElevation(output_, params_.g0); }
  /// No sample for longer than stale_after (or none yet): holding the last value.
  bool stale() const noexcept { return stale_; }
  bool received() const noexcept { return samples_ > 0; }
  /// s since the last sample at the last update() (0 before the first sample).
  double age() const noexcept { return age_; }
  double lastSample() const noexcept { return value1_; }

 private:
  TelescopeFollowerParams params_;
  double output_;
  double value0_ = 0, value1_ = 0, stamp0_ = 0, stamp1_ = 0;
  long samples_ = 0;
  double last_now_ = 0;
  bool have_now_ = false;
  bool stale_ = true;
  double age_ = 0;
};

}  // namespace hexapod::control
