#include "hexapod/io/actuator_health.hpp"

#include <cmath>
#include <stdexcept>

namespace hexapod::io {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

void validate(const ActuatorHealthParams& p) {
  if (!positive(p.period_s))
    throw std::invalid_argument("ActuatorHealthParams.period_s (s) must be finite and > 0");
  if (!positive(p.servo_time_constant_s))
    throw std::invalid_argument(
        "ActuatorHealthParams.servo_time_constant_s (s) must be finite and > 0");
  if (!positive(p.force_floor_n))
    throw std::invalid_argument("ActuatorHealthParams.force_floor_n (N) must be finite and > 0");
  if (!std::isfinite(p.force_relative) || p.force_relative < 0 || p.force_relative >= 0.5)
    throw std::invalid_argument(
        "ActuatorHealthParams.force_relative must be within 0..0.5 (a 50 % drive must trip)");
}

const char* toString(ActuatorFaultCode c) noexcept {
  switch (c) {
    case ActuatorFaultCode::None:
      return "none";
    case ActuatorFaultCode::ForceMismatch:
      return "force mismatch";
    case ActuatorFaultCode::Saturated:
      return "saturated";
    case ActuatorFaultCode::DriveSilent:
      return "drive silent";
    case ActuatorFaultCode::Stalled:
      return "actuator_io stalled";
    case ActuatorFaultCode::DriveRestarted:
      return "drive restarted";
    case ActuatorFaultCode::StartedEnabled:
      return "actuator_io started under an enabled controller";
  }
  return "?";
}

ActuatorHealth::ActuatorHealth(const ActuatorHealthParams& p) : p_(p) {
  validate(p_);
  decay_ = std::exp(-p_.period_s / p_.servo_time_constant_s);
}

void ActuatorHealth::demanded(const ActuatorDemand& d) noexcept {
  previous_ = demand_;
  demand_ = d.force_n;
  demand_brake_ = d.brake;
}

double ActuatorHealth::tolerance(int n) const noexcept {
  const auto i = static_cast<std::size_t>(n);
  // The last demand step covers a real-time drive that ran the cycle with the previous
  // demand (its command came late); the rest is the amplifier's gain and offset error.
  return p_.force_floor_n + p_.force_relative * std::abs(expected_[i]) +
         std::abs(demand_[i] - previous_[i]);
}

ActuatorVerdict ActuatorHealth::check(const ActuatorStatus& s) noexcept {
  ActuatorVerdict v;
  if (!s.valid) return v;
  if (seeded_ && s.cycle == cycle_) return v;  // judged already
  const std::uint64_t cycles = s.cycle > cycle_ ? s.cycle - cycle_ : 1;
  cycle_ = s.cycle;
  if (s.brake_engaged || demand_brake_) {
    seeded_ = false;
    return v;
  }
  if (!seeded_) {
    expected_ = s.force_n;
    seeded_ = true;
    return v;
  }
  const double a = cycles == 1 ? decay_ : std::pow(decay_, static_cast<double>(cycles));
  for (std::size_t n = 0; n < 6; ++n) expected_[n] = demand_[n] + (expected_[n] - demand_[n]) * a;
  for (std::size_t n = 0; n < 6; ++n) {
    const auto ch = static_cast<std::uint32_t>(n);
    if (s.saturated[n]) return {ActuatorFaultCode::Saturated, ch, expected_[n], s.force_n[n]};
    if (!(std::abs(s.force_n[n] - expected_[n]) <= tolerance(static_cast<int>(n))))
      return {ActuatorFaultCode::ForceMismatch, ch, expected_[n], s.force_n[n]};
  }
  // Follow the drive, not the model: small errors do not accumulate.
  expected_ = s.force_n;
  return v;
}

}  // namespace hexapod::io
