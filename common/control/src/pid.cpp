#include "hexapod/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexapod::control {

namespace {

void requireNonNegative(const Vector6d& v, const char* name) {
  if (!v.allFinite() || (v.array() < 0).any())
    throw std::invalid_argument(std::string("Pid6Params.") + name +
                                " must be finite and >= 0 in every channel");
}

}  // namespace

void validate(const Pid6Params& p) {
  requireNonNegative(p.kp, "kp");
  requireNonNegative(p.ki, "ki");
  requireNonNegative(p.kd, "kd");
  requireNonNegative(p.integral_limit, "integral_limit");
  if (!p.output_limit.allFinite() || (p.output_limit.array() <= 0).any())
    throw std::invalid_argument("Pid6Params.output_limit must be finite and > 0");
  if (!(p.derivative_time_constant >= 0) || !std::isfinite(p.derivative_time_constant))
    throw std::invalid_argument("Pid6Params.derivative_time_constant (s) must be >= 0");
  if (!(p.tracking_time > 0) || !std::isfinite(p.tracking_time))
    throw std::invalid_argument("Pid6Params.tracking_time (s) must be > 0");
  if (!(p.dt_min > 0) || !(p.dt_max >= p.dt_min) || !std::isfinite(p.dt_max))
    throw std::invalid_argument("Pid6Params.dt_min/dt_max (s): need 0 < dt_min <= dt_max");
}

Pid6Params pidFromBandwidth(double kd, double zero, double output_limit) {
  Pid6Params p;
  p.kd.setConstant(kd);
  p.kp.setConstant(2 * zero * kd);
  p.ki.setConstant(zero * zero * kd);
  p.output_limit.setConstant(output_limit);
  p.integral_limit.setConstant(0.5 * output_limit);
  p.derivative_time_constant = 1e-3;
  p.anti_windup = AntiWindup::BackCalculation;
  p.tracking_time = 0.05;
  validate(p);
  return p;
}

Pid6::Pid6(const Pid6Params& params) : params_(params) { validate(params_); }

void Pid6::reset() noexcept { state_ = Pid6State{}; }

bool Pid6::update(const Vector6d& desired, const Vector6d& measured, const Vector6d& desired_rate,
                  double dt, bool freeze_integrator) noexcept {
  if (!desired.allFinite() || !measured.allFinite() || !desired_rate.allFinite() ||
      !std::isfinite(dt))
    return false;
  dt = std::clamp(dt, params_.dt_min, params_.dt_max);
  Pid6State& s = state_;
  if (!s.initialised) {
    s.last_measurement = measured;
    s.rate.setZero();
    s.initialised = true;
  }
  // First-order low pass on the measured rate (backward Euler: stable for any dt).
  const double alpha = dt / (params_.derivative_time_constant + dt);
  for (int n = 0; n < 6; ++n) {
    const double raw = (measured(n) - s.last_measurement(n)) / dt;
    s.rate(n) += alpha * (raw - s.rate(n));
  }
  s.last_measurement = measured;

  std::uint8_t saturated = 0;
  for (int n = 0; n < 6; ++n) {
    const double e = desired(n) - measured(n);
    const double lim = params_.output_limit(n);
    const double ilim = params_.integral_limit(n);
    s.p_term(n) = params_.kp(n) * e;
    s.d_term(n) = params_.kd(n) * (desired_rate(n) - s.rate(n));
    const double pd = s.p_term(n) + s.d_term(n);
    double i = s.integral(n);
    const double unsat_before = pd + i;
    if (!freeze_integrator) {
      const double di = params_.ki(n) * e * dt;
      if (params_.anti_windup == AntiWindup::Conditional) {
        // Integrate unless saturated and the increment would push further into the limit.
        const double trial = pd + i + di;
        const bool into_limit = (trial > lim && di > 0) || (trial < -lim && di < 0);
        if (!into_limit) i += di;
      } else {
        const double sat = std::clamp(unsat_before, -lim, lim);
        i += di + (dt / params_.tracking_time) * (sat - unsat_before);
      }
      i = std::clamp(i, -ilim, ilim);
    }
    s.integral(n) = i;
    const double u = pd + i;
    s.output(n) = std::clamp(u, -lim, lim);
    if (u > lim || u < -lim) saturated |= static_cast<std::uint8_t>(1u << n);
  }
  s.saturated = saturated;
  return true;
}

}  // namespace hexapod::control
