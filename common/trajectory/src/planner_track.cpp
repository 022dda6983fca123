// Planner: the control period (step), tracking of a time-tagged stream, status.
//
// Tracking fades from the held pose into the stream: pose = interpolation between the held
// pose and the stream's target by a jerk-limited s(t) from 0 to 1, so the setpoint, its
// velocity and acceleration are continuous at the start whatever the stream does.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::trajectory {

namespace {

constexpr double kFd = 1e-3;          // s, finite-difference step of the tracking velocity
constexpr double kMinCapture = 0.2;   // s, shortest fade into a stream
constexpr std::size_t kEarlySamples = 64;

bool validPose(const Pose& p) {
  return p.position.allFinite() && p.rotation.coeffs().allFinite() && std::abs(p.rotation.norm() - 1) < 1e-6;
}

/// Pivot point on the straight line and rotation by slerp, `s` of the way from a to b.
Pose between(const Pose& a, const Pose& b, const Eigen::Vector3d& pivot, double s) {
  Pose out;
  out.rotation = a.rotation.slerp(s, b.rotation).normalized();
  const Eigen::Vector3d c = (1 - s) * a.toBase(pivot) + s * b.toBase(pivot);
  out.position = c - out.rotation * pivot;
  return out;
}

}  // namespace

// ---------------------------------------------------------------- control period

SetpointOut Planner::Impl::step(const PlannerInputs& in) {
  if (std::isfinite(in.time)) now = std::max(now, in.time);  // the clock never runs backwards
  estimate.reset();
  if (in.estimate && validPose(*in.estimate)) {
    estimate = *in.estimate;
    estimate->rotation.normalize();
    last_estimate_time = now;
  }
  controller_fault = in.controller_fault;
  controller_text = in.controller_text;
  const bool fault_since_enable =
      controller_fault && (!in.controller_report_time || *in.controller_report_time >= enabled_at);

  if (enabled()) {
    if (!estimate && now - last_estimate_time > cfg.estimate_timeout)
      enterFault(fmt("no valid pose estimate for %.3f s (check state_estimator)", now - last_estimate_time));
    else if (fault_since_enable && now - enabled_at > cfg.controller_grace)
      enterFault("controller: " + (controller_text.empty() ? std::string("in FAULT") : controller_text));
  }

  switch (state) {
    case PlannerState::Disabled:
    case PlannerState::Fault:
      // Follow the platform, so that ENABLE starts from where it is.
      if (estimate) holdAt(*estimate);
      break;
    case PlannerState::EnabledIdle:
      current = PoseSample{target, Vector6d::Zero(), Vector6d::Zero(), 1, true};
      break;
    case PlannerState::Moving: {
      current = motion->sample(now - motion_t0);
      if (current.done) {
        const CommandRef done = active;
        holdAt(motion->goal());
        active = {};
        settling = done;
        settle_deadline = now + cfg.settle_timeout;
        setState(PlannerState::EnabledIdle, done.id,
                 fmt("move %llu at its goal", static_cast<unsigned long long>(done.id)));
      }
      break;
    }
    case PlannerState::Stopping:
      current = motion->sample(now - motion_t0);
      if (current.done) finishStop();
      break;
    case PlannerState::Tracking:
      trackStep();
      break;
  }

  if (settling.active() && state == PlannerState::EnabledIdle) {
    if (inPosition()) {
      ack(settling, AckResult::Completed);
      settling = {};
    } else if (now > settle_deadline) {
      ack(settling, AckResult::Failed,
          fmt("not in position %.1f s after the move: ", cfg.settle_timeout) + positionError());
      settling = {};
    }
  }

  SetpointOut out;
  out.enable = enabled();
  out.sample = current;
  out.in_motion = moving() && !(state == PlannerState::Tracking && phase == TrackPhase::Waiting);
  out.command_id = active.id;
  return out;
}

// ---------------------------------------------------------------- tracking

std::string Planner::Impl::track(const TrackSample& s, double t) {
  if (std::isfinite(t)) now = std::max(now, t);
  if (state != PlannerState::Tracking || s.track_id != track_id) {
    // Keep it: the TRACK command may still be on its way (commands travel on another topic).
    if (s.track_id != 0 && std::isfinite(s.time) && s.pose.finite()) {
      early.push_back(s);
      if (early.size() > kEarlySamples) early.pop_front();
    }
    if (state != PlannerState::Tracking) return "not tracking";
    return fmt("not the active stream (%llu)", static_cast<unsigned long long>(track_id));
  }
  return pushSample(s, now);
}

std::string Planner::Impl::pushSample(const TrackSample& s, double t) {
  if (!std::isfinite(s.time) || !s.pose.finite()) return "malformed: non-finite time or pose";
  if (s.pose.translation.cwiseAbs().maxCoeff() > 1e3 || s.pose.rotation.cwiseAbs().maxCoeff() > 2 * M_PI)
    return "malformed: absurd pose";
  const double prev = stream.empty() ? s.time : stream.lastTime();
  TrackInterpolator next = stream;
  std::string why = next.push(s.time, s.pose, t);
  if (!why.empty()) return why;
  // The new sample reshapes the path from the previous sample on and the extrapolation past
  // it: check that stretch before it is used.
  const double end = s.time + cfg.tracking.max_extrapolation;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double tt = prev + (end - prev) * i / n;
    const TrackPoint p = next.at(tt);
    if (p.status == TrackPoint::Status::Lost || p.status == TrackPoint::Status::NotStarted) continue;
    if (const auto v = checker.checkPose(frame.toBase(p.pose), frame, limits.workspace)) {
      const std::string r = fmt("stream %llu sample %llu (t = %.3f s): path at t = %.3f s, ",
                                static_cast<unsigned long long>(s.track_id), static_cast<unsigned long long>(s.seq),
                                s.time, tt) +
                            formatUser(p.pose) + ", outside the workspace: " + v->limit;
      endTrack(AckResult::Failed, r);
      return r;
    }
  }
  stream = std::move(next);
  return {};
}

Pose Planner::Impl::trackingPose(double t) const {
  if (phase == TrackPhase::Waiting) return capture_from;
  const TrackPoint p = stream.at(t);
  // Before the first sample (a finite difference just after the fade began): still held.
  if (p.status == TrackPoint::Status::NotStarted || !p.pose.finite()) return capture_from;
  const Pose goal = frame.toBase(p.pose);
  if (phase == TrackPhase::Follow) return goal;
  const double s = capture.sample(t - capture_t0).position;
  return between(capture_from, goal, frame.pivot(), s);
}

PoseSample Planner::Impl::trackingSample(double t) const {
  PoseSample out;
  if (phase == TrackPhase::Waiting) {
    out.pose = target;
    return out;
  }
  // Central differences, but backward ones at the extrapolation bound: beyond it the stream
  // is held, and a difference across the bound would see a velocity step that is not there.
  const bool at_bound = t + kFd > stream.lastTime() + cfg.tracking.max_extrapolation;
  const double t1 = at_bound ? t - kFd : t;
  const Pose a = trackingPose(t1 - kFd), b = trackingPose(t1), c = trackingPose(t1 + kFd);
  out.pose = at_bound ? c : b;
  const Vector6d d1 = difference(c, b), d0 = difference(b, a);
  out.acceleration = (d1 - d0) / (kFd * kFd);
  out.velocity = at_bound ? (d1 / kFd + 0.5 * kFd * out.acceleration).eval() : ((d1 + d0) / (2 * kFd)).eval();
  return out;
}

void Planner::Impl::startCapture(const TrackPoint& p) {
  capture_from = target;
  capture_t0 = now;
  const Pose goal = frame.toBase(p.pose);
  const double d = (goal.toBase(frame.pivot()) - target.toBase(frame.pivot())).norm();
  const double a = rotationDistance(goal, target);
  // pose = (1 - s) held + s target: its acceleration is s'' (target - held) + 2 s' v + s a
  // and its jerk s''' (..) + 3 s'' v + 3 s' a + s j (v, a, j: the stream's). Half the limits
  // go to the fade itself; the fade is slow enough (s' <= 2/T, s'' <= 8/T^2) that the terms
  // in the stream's velocity take at most a quarter; the stream's own motion the rest.
  const double vt = p.velocity.head<3>().norm(), vr = p.velocity.tail<3>().norm();
  const auto& L = limits.motion;
  double tmin = kMinCapture;
  tmin = std::max({tmin, 16 * vt / L.translation.acceleration, 16 * vr / L.rotation.acceleration,
                   std::sqrt(96 * vt / L.translation.jerk), std::sqrt(96 * vr / L.rotation.jerk)});
  auto scaled = [](double lt, double dist, double lr, double ang, double cap) {
    double v = cap;
    if (dist > 0) v = std::min(v, 0.5 * lt / dist);
    if (ang > 0) v = std::min(v, 0.5 * lr / ang);
    return v;
  };
  trajectory::Limits s;
  s.velocity = scaled(L.translation.velocity, d, L.rotation.velocity, a, 2 / tmin);
  s.acceleration = scaled(L.translation.acceleration, d, L.rotation.acceleration, a, 8 / (tmin * tmin));
  s.jerk = scaled(L.translation.jerk, d, L.rotation.jerk, a, 32 / (tmin * tmin * tmin));
  capture = ScurveProfile(1.0, s);
  phase = TrackPhase::Capture;
}

void Planner::Impl::endTrack(AckResult res, const std::string& reason) {
  if (phase == TrackPhase::Waiting) {
    // Nothing moved yet: end at once.
    endActive(res, reason);
    setState(PlannerState::EnabledIdle, 0, reason);
    return;
  }
  stop_end_result = res;
  stop_end_reason = reason;
  startStop(false, reason, 0);
}

void Planner::Impl::trackStep() {
  const TrackPoint p = stream.at(now);
  if (phase == TrackPhase::Waiting) {
    current = PoseSample{target, Vector6d::Zero(), Vector6d::Zero(), 1, true};
    if (p.status == TrackPoint::Status::Interpolated) {
      startCapture(p);
    } else if (stream.empty() && now - track_start > cfg.tracking.timeout) {
      return endTrack(AckResult::Failed, fmt("no sample of stream %llu within %.3f s",
                                             static_cast<unsigned long long>(track_id), cfg.tracking.timeout));
    } else if (!stream.empty() && now > stream.lastTime() + cfg.tracking.max_extrapolation) {
      return endTrack(AckResult::Failed, fmt("stream %llu ended before it could be followed (last sample t = %.3f s)",
                                             static_cast<unsigned long long>(track_id), stream.lastTime()));
    }
    if (phase == TrackPhase::Waiting) return;
  }
  if (phase == TrackPhase::Capture && now - capture_t0 >= capture.duration()) phase = TrackPhase::Follow;
  // Past the extrapolation bound the stream has ended (or is lost): stop under control from
  // the extrapolated motion rather than hold still abruptly. One finite-difference step
  // early, so that the stop's start velocity and acceleration do not see the hold beyond.
  if (p.status == TrackPoint::Status::Lost || now + kFd > stream.lastTime() + cfg.tracking.max_extrapolation) {
    current = trackingSample(now);
    return endTrack(AckResult::Completed,
                    fmt("stream %llu ended: no sample after t = %.3f s, controlled stop",
                        static_cast<unsigned long long>(track_id), stream.lastTime()));
  }
  current = trackingSample(now);
}

// ---------------------------------------------------------------- status

Status Planner::Impl::status() const {
  Status s;
  s.state = state;
  s.in_position = state == PlannerState::EnabledIdle && inPosition();
  s.tolerance_translation = cfg.in_position_translation;
  s.tolerance_rotation = cfg.in_position_rotation;
  s.target = target_user;
  s.commanded = frame.fromBase(current.pose);
  s.commanded_base = current.pose;
  s.estimate_valid = estimate.has_value();
  if (estimate) {
    s.estimated_base = *estimate;
    s.estimated = frame.fromBase(*estimate);
  }
  s.pivot = frame.pivot();
  s.limits = limits;
  s.active_command_id = active.id;
  s.active_sender = active.sender;
  s.faults = faults;
  if (!enabled() && controller_fault && state != PlannerState::Fault)
    s.faults.push_back("controller: " + controller_text + " (cleared by the next ENABLE)");
  return s;
}

}  // namespace hexapod::trajectory
