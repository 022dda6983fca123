#include "hexapod/control/telescope_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod::control {

namespace {
void requirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("TelescopeFollowerParams.") + name +
                                " must be finite and > 0");
}
}  // namespace

void validate(const TelescopeFollowerParams& p) {
  if (!std::isfinite(p.initial_elevation))
    throw std::invalid_argument("TelescopeFollowerParams.initial_elevation (rad) not finite");
  requirePositive(p.stale_after, "stale_after (s)");
  if (!(p.max_extrapolation >= 0) || !std::isfinite(p.max_extrapolation))
    throw std::invalid_argument("TelescopeFollowerParams.max_extrapolation (s) must be >= 0");
  requirePositive(p.max_rate, "max_rate (rad/s)");
  requirePositive(p.g0, "g0 (m/s^2)");
}

TelescopeFollower::TelescopeFollower(const TelescopeFollowerParams& p)
    : params_((validate(p), p)), output_(p.initial_elevation), value1_(p.initial_elevation) {}

void TelescopeFollower::onSample(double elevation, double stamp) noexcept {
  if (!std::isfinite(elevation) || !std::isfinite(stamp)) return;
  if (samples_ > 0 && stamp == stamp1_) {
    value1_ = elevation;  // two in one tick of the clock: the newer value counts
    return;
  }
  if (samples_ > 0 && !(stamp > stamp1_)) return;
  value0_ = value1_;
  stamp0_ = stamp1_;
  value1_ = elevation;
  stamp1_ = stamp;
  ++samples_;
}

double TelescopeFollower::update(double now) noexcept {
  if (!std::isfinite(now)) return output_;
  const double dt = have_now_ ? std::max(0.0, now - last_now_) : 0.0;
  last_now_ = now;
  have_now_ = true;
  double target = params_.initial_elevation;
  if (samples_ > 0) {
    age_ = std::max(0.0, now - stamp1_);
    stale_ = age_ > params_.stale_after;
    target = value1_;
    if (!stale_ && samples_ > 1) {
      const double rate = std::clamp((value1_ - value0_) / (stamp1_ - stamp0_), -params_.max_rate,
                                     params_.max_rate);
      target += rate * std::min(age_, params_.max_extrapolation);
    }
  } else {
    stale_ = true;
    age_ = 0;
  }
  if (samples_ == 1 && dt == 0) {
    output_ = target;  // nothing to ramp from yet at the very first update
  } else {
    const double step = params_.max_rate * dt;
    output_ += std::clamp(target - output_, -step, step);
  }
  return output_;
}

}  // namespace hexapod::control
