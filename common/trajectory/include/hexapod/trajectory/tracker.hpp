#pragma once
// Tracking: a stream of time-tagged user-frame target poses (10-50 Hz from the TCS)
// interpolated at the control rate, with bounded extrapolation when a sample is late and a
// timeout after which the stream is lost (the planner then stops under control).
#include "hexapod/trajectory/user_frame.hpp"

#include <deque>
#include <string>

namespace hexapod::trajectory {

struct TrackConfig {
  double max_extrapolation = 0.1;  ///< s past the newest sample the pose is extrapolated
  double timeout = 0.5;            ///< s past the newest sample: stream lost
  double max_lead = 60;            ///< s: a sample further in the future is rejected
  std::size_t max_samples = 256;   ///< kept; the oldest no longer needed are dropped
};

struct TrackPoint {
  enum class Status { Interpolated, Extrapolated, Lost, NotStarted };
  Status status = Status::NotStarted;
  UserPose pose;
  Eigen::Matrix<double, 6, 1> velocity =
      Eigen::Matrix<double, 6, 1>::Zero();  ///< d(translation, rotation)/dt
  Eigen::Matrix<double, 6, 1> acceleration = Eigen::Matrix<double, 6, 1>::Zero();
};

class TrackInterpolator {
 public:
  explicit TrackInterpolator(const TrackConfig& config = {});
  /// Adds a sample for time `time` (s, the planner's clock) received at `now`. Returns ""
  /// or why it was refused (non-finite, not after the previous sample, already in the past
  /// by more than the extrapolation bound, too far ahead); a refused sample changes nothing.
  std::string push(double time, const UserPose& pose, double now);
  /// The target at time t: C1-continuous (cubic Hermite) between samples; before the first
  /// two samples bracket t: NotStarted (t before the first) / Extrapolated; past the newest
  /// by up to max_extrapolation: extrapolated linearly with the last velocity; past it by up
  /// to timeout: held at the last extrapolated pose (Extrapolated); later: Lost.
  TrackPoint at(double t) const;
  bool empty() const { return samples_.empty(); }
  double firstTime() const;
  double lastTime() const;
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    double time;
    UserPose pose;
  };
  TrackConfig config_;
  std::deque<Sample> samples_;
};

}  // namespace hexapod::trajectory
