// Interpolation of a time-tagged target stream (docs/trajectory.md, "Tracking").
#include "hexapod/trajectory/tracker.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace hexapod::trajectory {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 pack(const UserPose& u) {
  Vec6 v;
  v << u.translation, u.rotation;
  return v;
}

UserPose unpack(const Vec6& v) {
  UserPose u;
  u.translation = v.head<3>();
  u.rotation = v.tail<3>();
  return u;
}

}  // namespace

TrackInterpolator::TrackInterpolator(const TrackConfig& c) : config_(c) {
  if (!(c.max_extrapolation >= 0) || !std::isfinite(c.max_extrapolation))
    throw std::invalid_argument("TrackConfig.max_extrapolation must be finite and >= 0 s");
  if (!(c.timeout >= c.max_extrapolation) || !std::isfinite(c.timeout))
    throw std::invalid_argument("TrackConfig.timeout must be finite and >= max_extrapolation");
  if (!(c.max_lead > 0) || !std::isfinite(c.max_lead))
    throw std::invalid_argument("TrackConfig.max_lead must be finite and > 0 s");
  if (c.max_samples < 4) throw std::invalid_argument("TrackConfig.max_samples must be >= 4");
}

std::string TrackInterpolator::push(double time, const UserPose& pose, double now) {
  if (!std::isfinite(time) || !std::isfinite(now)) return "sample time is not finite";
  if (!pose.finite()) return "sample pose is not finite";
  if (!samples_.empty() && !(time > samples_.back().time))
    return fmt::format("sample time {:.6f} s is not after the previous sample's {:.6f} s", time,
                       samples_.back().time);
  if (time < now - config_.max_extrapolation)
    return fmt::format(
        "sample is stale: its time is {:.3f} s in the past (more than the {:.3f} s extrapolation "
        "bound)",
        now - time, config_.max_extrapolation);
  if (time > now + config_.max_lead)
    return fmt::format("sample is {:.3f} s ahead, more than the {:.3f} s allowed", time - now,
                       config_.max_lead);
  Sample s{time, pose};
  // Keep rotation angles continuous with the previous sample, so that interpolation never
  // goes the long way round across +-pi.
  if (!samples_.empty()) {
    for (int i = 0; i < 3; ++i) {
      const double prev = samples_.back().pose.rotation(i);
      s.pose.rotation(i) -= 2 * M_PI * std::round((s.pose.rotation(i) - prev) / (2 * M_PI));
    }
  }
  // The interval around `now` needs one sample before it for its tangent; older ones (by
  // more than the timeout, for a margin) are no longer needed.
  std::size_t unneeded = 0;
  while (samples_.size() - unneeded > 3 && samples_[unneeded + 2].time < now - config_.timeout)
    ++unneeded;
  if (samples_.size() - unneeded >= config_.max_samples)
    return fmt::format("too many samples queued: {} ahead of now, at most {} kept",
                       samples_.size() - unneeded, config_.max_samples);
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(unneeded));
  samples_.push_back(s);
  return "";
}

double TrackInterpolator::firstTime() const {
  return samples_.empty() ? NAN : samples_.front().time;
}
double TrackInterpolator::lastTime() const { return samples_.empty() ? NAN : samples_.back().time; }

TrackPoint TrackInterpolator::at(double t) const {
  TrackPoint out;
  if (samples_.empty() || !std::isfinite(t)) {
    out.status = samples_.empty() ? TrackPoint::Status::NotStarted : TrackPoint::Status::Lost;
    return out;
  }
  const std::size_t n = samples_.size();
  auto p = [&](std::size_t i) { return pack(samples_[i].pose); };
  auto tm = [&](std::size_t i) { return samples_[i].time; };
  if (t < tm(0)) {
    out.status = TrackPoint::Status::NotStarted;
    out.pose = samples_.front().pose;
    return out;
  }
  // Tangent at sample i: the derivative of the parabola through it and its neighbours
  // (exact for quadratics, also at the ends and for uneven spacing).
  auto tangent = [&](std::size_t i) -> Vec6 {
    if (n == 1) return Vec6::Zero();
    if (n == 2) return (p(1) - p(0)) / (tm(1) - tm(0));
    std::size_t a = i == 0 ? 0 : (i == n - 1 ? n - 3 : i - 1);  // first of the three points
    const double t0 = tm(a), t1 = tm(a + 1), t2 = tm(a + 2);
    const Vec6 d01 = (p(a + 1) - p(a)) / (t1 - t0), d12 = (p(a + 2) - p(a + 1)) / (t2 - t1);
    const Vec6 curv = (d12 - d01) / (t2 - t0);  // half the second derivative
    const double ti = tm(i);
    // Derivative of p(a) + d01 (t - t0) + curv (t - t0)(t - t1) at ti.
    return d01 + curv * ((ti - t0) + (ti - t1));
  };
  const double t_last = tm(n - 1);
  if (t >= t_last) {
    const double late = t - t_last;
    if (late > config_.timeout) {
      out.status = TrackPoint::Status::Lost;
      out.pose = samples_.back().pose;
      return out;
    }
    out.status =
        n >= 2 && late == 0 ? TrackPoint::Status::Interpolated : TrackPoint::Status::Extrapolated;
    const Vec6 m = tangent(n - 1);
    const double dt = std::min(late, config_.max_extrapolation);
    out.pose = unpack(p(n - 1) + m * dt);
    if (late <= config_.max_extrapolation) out.velocity = m;
    return out;
  }
  // The interval [tm(k), tm(k+1)] containing t (samples are few: a linear search from the
  // end, where the control loop asks).
  std::size_t k = n - 2;
  while (k > 0 && tm(k) > t) --k;
  const double h = tm(k + 1) - tm(k);
  const double s = (t - tm(k)) / h;
  const Vec6 p0 = p(k), p1 = p(k + 1), m0 = tangent(k) * h, m1 = tangent(k + 1) * h;
  // Cubic Hermite basis and its derivatives in s.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
               d11 = 3 * s2 - 2 * s;
  const double a00 = 12 * s - 6, a10 = 6 * s - 4, a01 = -12 * s + 6, a11 = 6 * s - 2;
  out.status = TrackPoint::Status::Interpolated;
  out.pose = unpack(h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1);
  out.velocity = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
  out.acceleration = (a00 * p0 + a10 * m0 + a01 * p1 + a11 * m1) / (h * h);
  return out;
}

}  // namespace hexapod::trajectory
