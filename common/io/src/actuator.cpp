#include "hexapod/io/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexapod::io {

void validate(const ActuatorLimits& l) {
  if (!(l.force_limit_n > 0) || !std::isfinite(l.force_limit_n))
    throw std::invalid_argument("ActuatorLimits.force_limit_n (N) must be finite and > 0");
  if (!(l.command_timeout_s > 0) || !std::isfinite(l.command_timeout_s))
    throw std::invalid_argument("ActuatorLimits.command_timeout_s (s) must be finite and > 0");
}

bool toDemand(const ActuatorLimits& l, const ActuatorRequest& r, ActuatorDemand& d) noexcept {
  d.source_seq = r.source_seq;
  d.source_time_ns = r.source_time_ns;
  d.brake = !r.force_mode;
  bool finite = true;
  for (std::size_t n = 0; n < 6; ++n) {
    const double f = r.force_n[n];
    const bool ok = std::isfinite(f);
    finite = finite && ok;
    d.force_n[n] = ok ? std::clamp(f, -l.force_limit_n, l.force_limit_n) : 0.0;
  }
  if (!finite) d.brake = true;
  return finite;
}

ActuatorOutput::ActuatorOutput(ActuatorDriver& driver, const ActuatorLimits& limits)
    : driver_(driver), limits_(limits) {
  validate(limits_);
}

bool ActuatorOutput::command(const ActuatorRequest& r, double now_s) {
  const bool ok = toDemand(limits_, r, demand_);
  last_command_s_ = now_s;
  have_command_ = true;
  stale_ = false;
  driver_.write(demand_);
  return ok;
}

bool ActuatorOutput::watchdog(double now_s) {
  if (have_command_ && now_s - last_command_s_ <= limits_.command_timeout_s) return false;
  stale_ = true;
  demand_.brake = true;
  driver_.write(demand_);
  return true;
}

void ActuatorOutput::brake() {
  demand_.brake = true;
  driver_.write(demand_);
}

}  // namespace hexapod::io
