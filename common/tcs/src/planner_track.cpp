// Planner: tracking of a time-tagged stream.
//
// Tracking fades from the held pose into the stream: pose = interpolation between the held
// pose and the stream's target by a jerk-limited s(t) from 0 to 1, so the setpoint, its
// velocity and acceleration are continuous at the start whatever the stream does.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::tcs {

namespace {

constexpr double kFd = 1e-3;         // s, finite-difference step of the tracking velocity
constexpr double kMinCapture = 0.2;  // s, shortest fade into a stream
constexpr std::size_t kEarlySamples = 64;

/// Pivot point on the straight line and rotation by slerp, `s` of the way from a to b.
Pose between(const Pose& a, const Pose& b, const Eigen::Vector3d& pivot, double s) {
  Pose out;
  out.rotation = a.rotation.slerp(s, b.rotation).normalized();
  const Eigen::Vector3d c = (1 - s) * a.toBase(pivot) + s * b.toBase(pivot);
  out.position = c - out.rotation * pivot;
  return out;
}

}  // namespace

// ---------------------------------------------------------------- tracking

std::string Planner::Impl::track(const TrackSample& s, double t) {
  if (std::isfinite(t)) now = std::max(now, t);
  if (state != PlannerState::Tracking || s.track_id != tracking.id) {
    // Keep it: the TRACK command may still be on its way (commands travel on another topic).
    if (s.track_id != 0 && std::isfinite(s.time) && s.pose.finite()) {
      tracking.early.push_back(s);
      if (tracking.early.size() > kEarlySamples) tracking.early.pop_front();
    }
    if (state != PlannerState::Tracking) return "not tracking";
    return fmt::format("not the active stream ({})", tracking.id);
  }
  return pushSample(s, now);
}

std::string Planner::Impl::pushSample(const TrackSample& s, double t) {
  if (!std::isfinite(s.time) || !s.pose.finite()) return "malformed: non-finite time or pose";
  if (s.pose.translation.cwiseAbs().maxCoeff() > 1e3 ||
      s.pose.rotation.cwiseAbs().maxCoeff() > 2 * M_PI)
    return "malformed: absurd pose";
  const double prev = tracking.stream.empty() ? s.time : tracking.stream.lastTime();
  TrackInterpolator next = tracking.stream;
  std::string why = next.push(s.time, s.pose, t);
  if (!why.empty()) return why;
  // The new sample reshapes the path from the previous sample on and the extrapolation past
  // it: check that stretch before it is used.
  const double end = s.time + cfg.tracking.max_extrapolation;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double tt = prev + (end - prev) * i / n;
    const TrackPoint p = next.at(tt);
    if (p.status == TrackPoint::Status::Lost || p.status == TrackPoint::Status::NotStarted)
      continue;
    if (const auto v = checker.checkPose(frame.toBase(p.pose), frame, limits.workspace)) {
      std::string r = fmt::format("stream {} sample {} (t = {:.3f} s): path at t = {:.3f} s, ",
                                  s.track_id, s.seq, s.time, tt) +
                      formatUser(p.pose) + ", outside the workspace: " + v->limit;
      endTrack(AckResult::Failed, r);
      return r;
    }
  }
  tracking.stream = std::move(next);
  return {};
}

Pose TrackState::pose(double t, const UserFrame& frame) const {
  if (phase == Phase::Waiting) return capture_from;
  const TrackPoint p = stream.at(t);
  // Before the first sample (a finite difference just after the fade began): still held.
  if (p.status == TrackPoint::Status::NotStarted || !p.pose.finite()) return capture_from;
  Pose goal = frame.toBase(p.pose);
  if (phase == Phase::Follow) return goal;
  const double s = capture.sample(t - capture_t0).position;
  return between(capture_from, goal, frame.pivot(), s);
}

PoseSample TrackState::sample(double t, const UserFrame& frame, const Pose& held,
                              double max_extrapolation) const {
  PoseSample out;
  if (phase == Phase::Waiting) {
    out.pose = held;
    return out;
  }
  // Central differences, but backward ones at the extrapolation bound: beyond it the stream
  // is held, and a difference across the bound would see a velocity step that is not there.
  const bool at_bound = t + kFd > stream.lastTime() + max_extrapolation;
  const double t1 = at_bound ? t - kFd : t;
  const Pose a = pose(t1 - kFd, frame), b = pose(t1, frame), c = pose(t1 + kFd, frame);
  out.pose = at_bound ? c : b;
  const Vector6d d1 = difference(c, b), d0 = difference(b, a);
  out.acceleration = (d1 - d0) / (kFd * kFd);
  out.velocity =
      at_bound ? (d1 / kFd + 0.5 * kFd * out.acceleration).eval() : ((d1 + d0) / (2 * kFd)).eval();
  return out;
}

PoseSample Planner::Impl::trackingSample(double t) const {
  return tracking.sample(t, frame, sp.target, cfg.tracking.max_extrapolation);
}

void Planner::Impl::startCapture(const TrackPoint& p) {
  tracking.capture_from = sp.target;
  tracking.capture_t0 = now;
  const Pose goal = frame.toBase(p.pose);
  const double d = (goal.toBase(frame.pivot()) - sp.target.toBase(frame.pivot())).norm();
  const double a = rotationDistance(goal, sp.target);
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
  s.acceleration =
      scaled(L.translation.acceleration, d, L.rotation.acceleration, a, 8 / (tmin * tmin));
  s.jerk = scaled(L.translation.jerk, d, L.rotation.jerk, a, 32 / (tmin * tmin * tmin));
  tracking.capture = ScurveProfile(1.0, s);
  tracking.phase = TrackState::Phase::Capture;
}

void Planner::Impl::endTrack(AckResult res, const std::string& reason) {
  if (tracking.phase == TrackState::Phase::Waiting) {
    // Nothing moved yet: end at once.
    endActive(res, reason);
    setState(PlannerState::EnabledIdle, 0, reason);
    return;
  }
  owed.stop_end_result = res;
  owed.stop_end_reason = reason;
  startStop(false, reason, 0);
}

void Planner::Impl::trackStep() {
  const TrackPoint p = tracking.stream.at(now);
  if (tracking.phase == TrackState::Phase::Waiting) {
    sp.current = PoseSample{sp.target, Vector6d::Zero(), Vector6d::Zero(), 1, true};
    if (p.status == TrackPoint::Status::Interpolated) {
      startCapture(p);
    } else if (tracking.stream.empty() && now - tracking.start > cfg.tracking.timeout) {
      return endTrack(AckResult::Failed, fmt::format("no sample of stream {} within {:.3f} s",
                                                     tracking.id, cfg.tracking.timeout));
    } else if (!tracking.stream.empty() &&
               now > tracking.stream.lastTime() + cfg.tracking.max_extrapolation) {
      return endTrack(
          AckResult::Failed,
          fmt::format("stream {} ended before it could be followed (last sample t = {:.3f} s)",
                      tracking.id, tracking.stream.lastTime()));
    }
    if (tracking.phase == TrackState::Phase::Waiting) return;
  }
  if (tracking.phase == TrackState::Phase::Capture &&
      now - tracking.capture_t0 >= tracking.capture.duration())
    tracking.phase = TrackState::Phase::Follow;
  // Past the extrapolation bound the stream has ended (or is lost): stop under control from
  // the extrapolated motion rather than hold still abruptly. One finite-difference step
  // early, so that the stop's start velocity and acceleration do not see the hold beyond.
  if (p.status == TrackPoint::Status::Lost ||
      now + kFd > tracking.stream.lastTime() + cfg.tracking.max_extrapolation) {
    sp.current = trackingSample(now);
    return endTrack(AckResult::Completed,
                    fmt::format("stream {} ended: no sample after t = {:.3f} s, controlled stop",
                                tracking.id, tracking.stream.lastTime()));
  }
  sp.current = trackingSample(now);
}

}  // namespace hexapod::tcs
