#include "hexapod/tcs/compensation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod::tcs {

void validate(const CompensationParams& p) {
  static const char* axis[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int a = 0; a < 6; ++a) {
    for (int i = 0; i < kCompensationTerms; ++i) {
      if (!std::isfinite(p.axes[a].elevation[i]) || !std::isfinite(p.axes[a].temperature[i]))
        throw std::invalid_argument(std::string("CompensationParams.axes.") + axis[a] +
                                    ": coefficient " + std::to_string(i) + " not finite");
    }
    if (p.axes[a].temperature[0] != 0)
      throw std::invalid_argument(std::string("CompensationParams.axes.") + axis[a] +
                                  ".temperature[0] must be 0 (the constant is elevation[0])");
  }
  if (!(p.reference_temperature > 0) || !std::isfinite(p.reference_temperature))
    throw std::invalid_argument("CompensationParams.reference_temperature (K) must be > 0");
  if (!(p.catch_up_time > 0) || !std::isfinite(p.catch_up_time))
    throw std::invalid_argument("CompensationParams.catch_up_time (s) must be finite and > 0");
}

Compensation::Compensation(const CompensationParams& p)
    : params_((validate(p), p)), enabled_(p.enabled) {}

Vector6d Compensation::model(double elevation, double temperature) const noexcept {
  Vector6d out;
  const double dt = temperature - params_.reference_temperature;
  for (int a = 0; a < 6; ++a) {
    const CompensationAxis& c = params_.axes[static_cast<std::size_t>(a)];
    double v = 0, e = 1, t = 1;
    for (int i = 0; i < kCompensationTerms; ++i) {
      v += c.elevation[static_cast<std::size_t>(i)] * e;
      if (i > 0) v += c.temperature[static_cast<std::size_t>(i)] * t;
      e *= elevation;
      t *= dt;
    }
    out(a) = v;
  }
  return out;
}

void Compensation::setEnabled(bool on) noexcept {
  if (on == enabled_) return;
  enabled_ = on;
  switch_pending_ = true;
}

const Vector6d& Compensation::update(double now, double elevation, double temperature,
                                     bool exposing) noexcept {
  Vector6d target = Vector6d::Zero();
  if (enabled_ && std::isfinite(elevation) && std::isfinite(temperature))
    target = model(elevation, temperature);
  if (!started_) {
    // Start-up: the first demand already carries the compensation (nothing to blend from).
    started_ = true;
    applied_ = held_ = target;
  }
  frozen_ = exposing || switch_pending_;
  if (frozen_) {
    if (!was_frozen_) held_ = applied_;
    applied_ = held_;
    blending_ = false;
  } else {
    if (was_frozen_) {
      blending_ = true;
      blend_start_ = now;
    }
    if (blending_) {
      const double s = std::clamp((now - blend_start_) / params_.catch_up_time, 0.0, 1.0);
      const double w = s * s * (3 - 2 * s);  // smoothstep: C1, 0 -> 1
      applied_ = (1 - w) * held_ + w * target;
      if (s >= 1) blending_ = false;
    } else {
      applied_ = target;
    }
  }
  was_frozen_ = frozen_;
  return applied_;
}

}  // namespace hexapod::tcs
