// Planner: the control period (the setpoint generator: inputs, faults, the active motion,
// completion of a settling move) and the status.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::tcs {

namespace {

bool validPose(const Pose& p) {
  return p.position.allFinite() && p.rotation.coeffs().allFinite() &&
         std::abs(p.rotation.norm() - 1) < 1e-6;
}

}  // namespace

// ---------------------------------------------------------------- control period

SetpointOut Planner::Impl::step(const PlannerInputs& in) {
  if (std::isfinite(in.time)) now = std::max(now, in.time);  // the clock never runs backwards
  if (comp) {
    if (in.telescope) {
      // The first telescope state under a holding hexapod: no step, wait for a demand.
      if (!telescope && enabled()) comp->startHeld();
      telescope = in.telescope;
    }
    if (telescope)
      comp->update(now, telescope->elevation, telescope->temperature, telescope->exposing);
  }
  seen.estimate.reset();
  if (in.estimate && validPose(*in.estimate)) {
    seen.estimate = *in.estimate;
    seen.estimate->rotation.normalize();
    // The planner works in demand space: the platform, less the compensation applied.
    if (comp) seen.estimate = compensate(*seen.estimate, -1.0);
    seen.last_estimate_time = now;
  }
  seen.controller_fault = in.controller_fault;
  seen.controller_text = in.controller_text;
  const bool fault_since_enable =
      seen.controller_fault &&
      (!in.controller_report_time || *in.controller_report_time >= seen.enabled_at);

  // In motion the plan must not run on without the tracker (issue 13, network partition):
  // judged on the arrival age, not on the 0.1 s staleness that makes the estimate absent.
  const bool lost = moving() && in.estimate_age && !(*in.estimate_age <= cfg.lost_tracker_age);
  if (!lost)
    seen.lost_since = NAN;
  else if (std::isnan(seen.lost_since))
    seen.lost_since = now;

  if (enabled()) {
    if (lost && now - seen.lost_since >= kLostTrackerConfirm - 1e-9)
      enterFault(fmt::format(
          "lost the tracker: no PlatformState for {:.0f} ms while moving; the plan stopped "
          "(check the network to the tracker and state_estimator)",
          1e3 * std::min(*in.estimate_age, 1e6)));
    else if (!seen.estimate && now - seen.last_estimate_time > cfg.estimate_timeout)
      enterFault(fmt::format("no valid pose estimate for {:.3f} s (check state_estimator)",
                             now - seen.last_estimate_time));
    else if (fault_since_enable && now - seen.enabled_at > cfg.controller_grace)
      enterFault("controller: " +
                 (seen.controller_text.empty() ? std::string("in FAULT") : seen.controller_text));
  }

  switch (state) {
    case PlannerState::Disabled:
    case PlannerState::Fault:
      // Follow the platform, so that ENABLE starts from where it is.
      if (seen.estimate) holdAt(*seen.estimate);
      break;
    case PlannerState::EnabledIdle:
      sp.current = PoseSample{sp.target, Vector6d::Zero(), Vector6d::Zero(), 1, true};
      break;
    case PlannerState::Moving: {
      sp.current = sp.motion->sample(now - sp.motion_t0);
      if (sp.current.done) {
        const CommandRef done = owed.active;
        holdAt(sp.motion->goal());
        owed.active = {};
        owed.settling = done;
        owed.settle_deadline = now + cfg.settle_timeout;
        setState(PlannerState::EnabledIdle, done.id, fmt::format("move {} at its goal", done.id));
      }
      break;
    }
    case PlannerState::Stopping:
      sp.current = sp.motion->sample(now - sp.motion_t0);
      if (sp.current.done) finishStop();
      break;
    case PlannerState::Tracking:
      trackStep();
      break;
  }

  if (owed.settling.active() && state == PlannerState::EnabledIdle) {
    if (inPosition()) {
      ack(owed.settling, AckResult::Completed);
      owed.settling = {};
    } else if (now > owed.settle_deadline) {
      ack(owed.settling, AckResult::Failed,
          fmt::format("not in position {:.1f} s after the move: ", cfg.settle_timeout) +
              positionError());
      owed.settling = {};
    }
  }

  SetpointOut out;
  out.enable = enabled();
  out.sample = sp.current;
  if (comp) out.sample.pose = compensate(sp.current.pose, +1.0);
  out.in_motion = moving() && !(state == PlannerState::Tracking &&
                                tracking.phase == TrackState::Phase::Waiting);
  out.command_id = owed.active.id;
  return out;
}

// ---------------------------------------------------------------- status

Status Planner::Impl::status() const {
  Status s;
  s.state = state;
  s.in_position = state == PlannerState::EnabledIdle && inPosition();
  s.tolerance_translation = cfg.in_position_translation;
  s.tolerance_rotation = cfg.in_position_rotation;
  s.target = sp.target_user;
  s.commanded = frame.fromBase(sp.current.pose);
  s.commanded_base = sp.current.pose;
  s.estimate_valid = seen.estimate.has_value();
  if (seen.estimate) {
    s.estimated_base = *seen.estimate;
    s.estimated = frame.fromBase(*seen.estimate);
  }
  s.pivot = frame.pivot();
  s.limits = limits;
  s.active_command_id = owed.active.id;
  s.active_sender = owed.active.sender;
  s.faults = faults;
  if (comp) {
    s.compensation_configured = true;
    s.compensation_enabled = comp->enabled();
    s.compensation_frozen = comp->frozen();
    s.compensation_catching_up = comp->catchingUp();
    s.compensation = comp->applied();
  }
  if (!enabled() && seen.controller_fault && state != PlannerState::Fault)
    s.faults.push_back("controller: " + seen.controller_text + " (cleared by the next ENABLE)");
  return s;
}

}  // namespace hexapod::tcs
