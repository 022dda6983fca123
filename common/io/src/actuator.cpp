#include "hexapod/io/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexapod::io {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0; }
const ActuatorLimits& checked(const ActuatorLimits& l) {
  validate(l);
  return l;
}
}  // namespace

void validate(const ActuatorLimits& l) {
  if (!positive(l.force_limit_n))
    throw std::invalid_argument("ActuatorLimits.force_limit_n (N) must be finite and > 0");
  if (!positive(l.command_timeout_s))
    throw std::invalid_argument("ActuatorLimits.command_timeout_s (s) must be finite and > 0");
  if (!positive(l.stall_fault_s) || l.stall_fault_s < 2 * l.command_timeout_s)
    throw std::invalid_argument(
        "ActuatorLimits.stall_fault_s (s) must be finite and >= 2 command_timeout_s");
  validate(l.health);
}

const char* toString(Refusal r) noexcept {
  switch (r) {
    case Refusal::None:
      return "accepted";
    case Refusal::BadMode:
      return "unknown mode";
    case Refusal::BadState:
      return "bad controller state";
    case Refusal::NonFinite:
      return "non-finite force";
    case Refusal::OverLimit:
      return "force over the amplifier limit";
    case Refusal::OutOfSequence:
      return "older than the last applied command";
    case Refusal::Stale:
      return "older than one hardware cycle";
    case Refusal::Ahead:
      return "ahead of the hardware cycle";
    case Refusal::NoStatus:
      return "no drive status yet";
    case Refusal::Quarantine:
      return "queued during the own stall";
    case Refusal::OtherWriter:
      return "from a second writer while the controller's is alive";
    case Refusal::kCount:
      break;
  }
  return "?";
}

void toDemand(const ActuatorRequest& r, ActuatorDemand& d) noexcept {
  d.source_seq = r.source_seq;
  d.source_time_ns = r.source_time_ns;
  d.brake = r.mode != kModeForce;
  d.force_n = r.force_n;
}

ActuatorOutput::ActuatorOutput(ActuatorDriver& driver, const ActuatorLimits& limits)
    : driver_(driver), limits_(checked(limits)), health_(limits_.health) {}

void ActuatorOutput::writeBrake() noexcept {
  demand_.brake = true;
  driver_.write(demand_);
  health_.demanded(demand_);
}

void ActuatorOutput::latch(const ActuatorVerdict& v) noexcept {
  fault_ = v;
  ++fault_changes_;
  writeBrake();  // at once, whatever the command that follows says
}

void ActuatorOutput::ran(double now_s) noexcept {
  if (limits_.lockstep) return;
  // Awake, this process runs at least every command_timeout (a command or the watchdog); a
  // longer gap is its own stall (SIGSTOP, the host): what it finds queued is old.
  const double gap = now_s - last_run_s_;
  if (have_run_ && gap > 2 * limits_.command_timeout_s) {
    ++stalls_;
    last_stall_s_ = gap;
    quarantine_until_s_ = now_s + limits_.command_timeout_s;
    resume_s_ = now_s;
    if (gap > limits_.stall_fault_s && !latched())
      latch({ActuatorFaultCode::Stalled, kAllActuators, 0, 0});
    else
      writeBrake();
  }
  last_run_s_ = now_s;
  have_run_ = true;
}

bool ActuatorOutput::silent(const ActuatorRequest& r, const ActuatorStatus& s,
                            double now_s) const noexcept {
  // Lockstep: the simulator steps only on an accepted drive, so a silent status freezes the
  // plant (safe); judging it by a command's sample would let one garbage sample trip it.
  (void)r;
  if (limits_.lockstep) return false;
  // A status that came before the own stall ended is not the drive's silence.
  const double age = resume_s_ >= 0 ? std::min(s.age_s, now_s - resume_s_) : s.age_s;
  // Silent for stall_fault_s latches. A shorter gap (a status late by a host stall of 10-20 ms,
  // common on a shared machine) is a hold, not a fault: the commands answer samples ahead of
  // the last status (refused as Ahead) and the watchdog brakes after command_timeout_s.
  return age > limits_.stall_fault_s;
}

bool ActuatorOutput::releasable(const ActuatorStatus& s, double now_s) const noexcept {
  if (!s.valid) return false;
  if (!limits_.lockstep && s.age_s > limits_.command_timeout_s) return false;
  (void)now_s;
  const ActuatorHealthParams& h = limits_.health;
  for (std::size_t n = 0; n < 6; ++n) {
    if (s.saturated[n]) return false;
    // Braked, the drive holds the demanded force (the holding feed-forward): a dead or weak
    // drive shows here before the brakes open.
    const double tol = h.force_floor_n + h.force_relative * std::abs(demand_.force_n[n]);
    if (!(std::abs(s.force_n[n] - demand_.force_n[n]) <= tol)) return false;
  }
  return true;
}

Refusal ActuatorOutput::judge(const ActuatorRequest& r, const ActuatorStatus& s,
                              double now_s) const noexcept {
  // The writer first: a well-formed command from a second writer is still not the
  // controller's. The owner is let go once silent for a watchdog period (a restarted
  // controller comes back as a new writer).
  if (r.writer != 0 && writer_ != 0 && r.writer != writer_ &&
      now_s - last_command_s_ < limits_.command_timeout_s)
    return Refusal::OtherWriter;
  if (r.mode != kModeBrake && r.mode != kModeForce) return Refusal::BadMode;
  if (r.controller_state > kControllerStateMax) return Refusal::BadState;
  const bool force = r.mode == kModeForce;
  if (force && r.controller_state != kControllerEnabled) return Refusal::BadState;
  for (double f : r.force_n) {
    if (!std::isfinite(f)) return Refusal::NonFinite;
    // A BRAKE's forces only share the load while the brakes close (the law's gravity hold,
    // not clamped by it): clamped in toDemand, never a reason to refuse the brake.
    if (force && std::abs(f) > limits_.force_limit_n) return Refusal::OverLimit;
  }
  if (have_seq_ && r.source_seq < last_seq_) return Refusal::OutOfSequence;
  if (s.valid) {
    if (r.source_seq > s.cycle + limits_.max_cycle_lead) return Refusal::Ahead;
    // A brake is safe at any age (the controller's keep-alive repeats its last sample).
    if (force && r.source_seq + limits_.max_cycle_lag < s.cycle) return Refusal::Stale;
  } else if (force) {
    return Refusal::NoStatus;
  }
  if (force && !limits_.lockstep && now_s < quarantine_until_s_) return Refusal::Quarantine;
  return Refusal::None;
}

Refusal ActuatorOutput::command(const ActuatorRequest& r, double now_s) {
  ran(now_s);
  const ActuatorStatus s = driver_.status();
  if (s.valid) {
    if (have_status_ && s.cycle < last_status_cycle_) {
      // The hardware (or the simulator) restarted: its sequence starts again, and it resumes
      // force only after the operator's clear + enable.
      have_seq_ = false;
      if (!latched()) latch({ActuatorFaultCode::DriveRestarted, kAllActuators, 0, 0});
    }
    last_status_cycle_ = s.cycle;
    have_status_ = true;
    if (!latched()) {
      const ActuatorVerdict v = health_.check(s);
      if (v.code != ActuatorFaultCode::None) latch(v);
    }
  }
  Refusal why = judge(r, s, now_s);
  // Silence is judged on FORCE commands that are sound otherwise: while the simulator (or
  // the field bus) stalls the controller's timer sends BRAKE, and that is no silent drive.
  const bool sound = why == Refusal::None || why == Refusal::Ahead || why == Refusal::Stale;
  if (sound && r.mode == kModeForce && s.valid && !latched() && silent(r, s, now_s))
    latch({ActuatorFaultCode::DriveSilent, kAllActuators, 0, 0});
  if (why != Refusal::None) {
    ++refused_[static_cast<std::size_t>(why)];
    ++refused_total_;
    last_refusal_ = why;
    return why;
  }
  // Started (or restarted after a kill) under an enabled controller: no force until the
  // operator's clear + enable, as after any other fault.
  if (!have_accepted_ && r.controller_state == kControllerEnabled && !latched())
    latch({ActuatorFaultCode::StartedEnabled, kAllActuators, 0, 0});
  have_accepted_ = true;
  // The latch opens on the controller's enable edge (the TCS's clear + enable) if the drive
  // is healthy; only accepted commands count for the edge, so garbage cannot fake one.
  const bool edge = r.controller_state == kControllerEnabled && last_state_ != kControllerEnabled;
  if (latched() && edge && releasable(s, now_s)) {
    fault_ = {};
    ++fault_changes_;
    health_.reset();
  }
  last_state_ = r.controller_state;
  last_seq_ = r.source_seq;
  have_seq_ = true;
  writer_ = r.writer;
  last_command_s_ = now_s;
  have_command_ = true;
  stale_ = false;
  toDemand(r, demand_);
  if (demand_.brake)
    for (double& f : demand_.force_n)
      f = std::clamp(f, -limits_.force_limit_n, limits_.force_limit_n);
  if (latched()) demand_.brake = true;
  driver_.write(demand_);
  health_.demanded(demand_);
  return Refusal::None;
}

bool ActuatorOutput::watchdog(double now_s) {
  ran(now_s);
  if (have_command_ && now_s - last_command_s_ <= limits_.command_timeout_s) return false;
  stale_ = true;
  writeBrake();
  return true;
}

void ActuatorOutput::brake() { writeBrake(); }

}  // namespace hexapod::io
