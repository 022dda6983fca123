#include "hexapod/control/loop_checks.hpp"

#include "checks.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexapod::control {

const char* toString(SampleFault f) noexcept {
  switch (f) {
    case SampleFault::None:
      return "ok";
    case SampleFault::OtherWriter:
      return "second writer";
    case SampleFault::Duplicate:
      return "duplicate sequence";
    case SampleFault::OutOfOrder:
      return "old sequence";
    case SampleFault::TooFarAhead:
      return "sequence too far ahead";
    case SampleFault::NotFinite:
      return "not finite";
    case SampleFault::Quaternion:
      return "quaternion norm";
    case SampleFault::Length:
      return "length";
    case SampleFault::Workspace:
      return "position";
    case SampleFault::Rotation:
      return "rotation";
    case SampleFault::Inconsistent:
      return "lengths vs pose";
    case SampleFault::Rate:
      return "rate";
    case SampleFault::Jump:
      return "length step";
    case SampleFault::Acceleration:
      return "acceleration";
  }
  return "?";
}

void describe(const Verdict& v, char* buf, std::size_t size) noexcept {
  if (size == 0) return;
  const char* unit = "";
  switch (v.fault) {
    case SampleFault::Length:
    case SampleFault::Workspace:
    case SampleFault::Inconsistent:
    case SampleFault::Jump:
      unit = " m";
      break;
    case SampleFault::Rate:
      unit = " m/s";
      break;
    case SampleFault::Acceleration:
      unit = " m/s^2";
      break;
    case SampleFault::Rotation:
      unit = " rad";
      break;
    default:
      break;
  }
  fmt::format_to_n_result<char*> r{buf, 0};
  if (v.fault == SampleFault::OtherWriter)
    r = fmt::format_to_n(buf, size - 1, "{} (another one is in use)", toString(v.fault));
  else if (v.fault == SampleFault::Duplicate || v.fault == SampleFault::OutOfOrder ||
           v.fault == SampleFault::TooFarAhead)
    r = fmt::format_to_n(buf, size - 1, "{} {:.0f} (limit {:.0f})", toString(v.fault), v.value,
                         v.limit);
  else if (v.fault == SampleFault::Workspace)
    r = fmt::format_to_n(buf, size - 1, "{} {} {:.6g}{} (limit {:.6g})", toString(v.fault),
                         "xyz"[std::clamp(v.channel, 0, 2)], v.value, unit, v.limit);
  else if (v.channel >= 0)
    r = fmt::format_to_n(buf, size - 1, "{} of sensor {} {:.6g}{} (limit {:.6g})",
                         toString(v.fault), v.channel + 1, v.value, unit, v.limit);
  else
    r = fmt::format_to_n(buf, size - 1, "{} {:.6g}{} (limit {:.6g})", toString(v.fault), v.value,
                         unit, v.limit);
  *r.out = '\0';
}

// ------------------------------------------------------------------ stream

bool StreamGate::silent(std::int64_t now_ns) const noexcept {
  return static_cast<double>(now_ns - last_.arrival_ns) * 1e-9 > params_.resync_after;
}

bool StreamGate::continuous(const SampleMeta& m) const noexcept {
  return any_ && !silent(m.arrival_ns);
}

Verdict StreamGate::check(const SampleMeta& m, bool same_content) const noexcept {
  if (!continuous(m)) return {};
  const auto d = [](std::uint64_t x) { return static_cast<double>(x); };
  if (m.writer != last_.writer) return {SampleFault::OtherWriter, -1, d(m.writer), d(last_.writer)};
  if (m.seq < last_.seq) return {SampleFault::OutOfOrder, -1, d(m.seq), d(last_.seq)};
  if (m.seq == last_.seq && !params_.allow_repeat && !same_content)
    return {SampleFault::Duplicate, -1, d(m.seq), d(last_.seq)};
  // Sequence 0 is no sequence (a real-time setpoint has no sensor sample behind it; the
  // lockstep planner's ticks before the first one): whatever follows it is not ahead of it.
  if (last_.seq != 0 && m.seq - last_.seq > params_.max_ahead)
    return {SampleFault::TooFarAhead, -1, d(m.seq), d(last_.seq + params_.max_ahead)};
  return {};
}

void StreamGate::accept(const SampleMeta& m) noexcept {
  last_ = m;
  any_ = true;
}

// ------------------------------------------------------------------ pose

namespace {

bool finite(const Eigen::Vector3d& p, const Eigen::Vector4d& q) noexcept {
  return p.allFinite() && q.allFinite();
}

Pose poseOf(const Eigen::Vector3d& p, const Eigen::Vector4d& q) noexcept {
  Pose o;
  o.position = p;
  o.rotation = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized();
  return o;
}

/// First channel whose |a - b| > tol (or is NaN), with its value.
Verdict worstDifference(const Vector6d& a, const Vector6d& b, double tol, SampleFault f) noexcept {
  for (int n = 0; n < 6; ++n) {
    const double e = std::abs(a(n) - b(n));
    if (!(e <= tol)) return {f, n, e, tol};
  }
  return {};
}

void checkStreamLimits(const StreamParams& s, const char* who) {
  detail::requirePositive(s.resync_after, who);
  if (s.max_ahead == 0) throw std::invalid_argument(std::string(who) + ": max_ahead must be >= 1");
}

}  // namespace

Verdict checkPose(const PoseEnvelope& e, const Eigen::Vector3d& position,
                  const Eigen::Vector4d& wxyz) noexcept {
  if (!finite(position, wxyz)) return {SampleFault::NotFinite, -1, NAN, 0};
  const double norm = wxyz.norm();
  if (!(std::abs(norm - 1) <= e.quaternion_tolerance))
    return {SampleFault::Quaternion, -1, norm, 1};
  const double max_rot = e.workspace.max_rotation + e.rotation_margin;
  // A rotation by theta about the pivot moves the origin by 2 |pivot| sin(theta / 2) <= |pivot|
  // theta: the box of the origin is the workspace's widened by that.
  const double reach = e.pivot_lever * max_rot + e.translation_margin;
  for (int i = 0; i < 3; ++i) {
    const double d = std::abs(position(i) - e.workspace.home.position(i));
    const double lim = e.workspace.translation_half_range(i) + reach;
    if (!(d <= lim)) return {SampleFault::Workspace, i, d, lim};
  }
  const Eigen::Quaterniond q(wxyz(0) / norm, wxyz(1) / norm, wxyz(2) / norm, wxyz(3) / norm);
  const Eigen::Quaterniond h = e.workspace.home.rotation.normalized();
  const double c = std::min(1.0, std::abs(q.dot(h)));
  const double angle = 2 * std::acos(c);
  if (!(angle <= max_rot)) return {SampleFault::Rotation, -1, angle, max_rot};
  return {};
}

namespace {

void validateEnvelope(const PoseEnvelope& e, const char* who) {
  const std::string w(who);
  if (!e.workspace.translation_half_range.allFinite() ||
      !(e.workspace.translation_half_range.array() > 0).all())
    throw std::invalid_argument(w + ".envelope.workspace.translation_half_range must be > 0");
  detail::requirePositive(e.workspace.max_rotation,
                          (w + ".envelope.workspace.max_rotation (rad)").c_str());
  if (!(e.pivot_lever >= 0) || !std::isfinite(e.pivot_lever))
    throw std::invalid_argument(w + ".envelope.pivot_lever (m) must be >= 0");
  if (!(e.translation_margin >= 0) || !(e.rotation_margin >= 0) ||
      !std::isfinite(e.translation_margin) || !std::isfinite(e.rotation_margin))
    throw std::invalid_argument(w + ".envelope margins must be finite and >= 0");
  detail::requirePositive(e.quaternion_tolerance, (w + ".envelope.quaternion_tolerance").c_str());
}

void validateStroke(double lo, double hi, const char* who) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0) || !(hi > lo))
    throw std::invalid_argument(std::string(who) +
                                ": min_length / max_length must be finite, 0 < min < max");
}

Verdict checkLengths(const Vector6d& L, double lo, double hi, std::uint8_t mask) noexcept {
  for (int n = 0; n < 6; ++n) {
    if (!(mask & (1u << n))) continue;
    if (!std::isfinite(L(n))) return {SampleFault::NotFinite, n, L(n), 0};
    if (L(n) < lo) return {SampleFault::Length, n, L(n), lo};
    if (L(n) > hi) return {SampleFault::Length, n, L(n), hi};
  }
  return {};
}

}  // namespace

// ------------------------------------------------------------------ setpoint

void validate(const SetpointLimits& l) {
  validateStroke(l.min_length, l.max_length, "SetpointLimits");
  validateEnvelope(l.envelope, "SetpointLimits");
  detail::requirePositive(l.max_rate, "SetpointLimits.max_rate (m/s)");
  detail::requirePositive(l.max_acceleration, "SetpointLimits.max_acceleration (m/s^2)");
  detail::requirePositive(l.length_tolerance, "SetpointLimits.length_tolerance (m)");
  detail::requirePositive(l.period, "SetpointLimits.period (s)");
  checkStreamLimits(l.stream, "SetpointLimits.stream.resync_after (s)");
}

SetpointChecker::SetpointChecker(const LegSet& sensors, const SetpointLimits& l)
    : sensors_(sensors), limits_((validate(l), l)), gate_(l.stream) {
  detail::requireLegs(sensors, "SetpointChecker sensors");
}

Verdict SetpointChecker::judge(const SetpointSample& s) const noexcept {
  const SetpointLimits& l = limits_;
  if (Verdict v = gate_.check(s.meta, false); !v.ok()) return v;
  for (int n = 0; n < 6; ++n)
    if (!std::isfinite(s.rates(n))) return {SampleFault::NotFinite, n, s.rates(n), 0};
  const double tol = l.length_tolerance;
  if (Verdict v = checkLengths(s.lengths, l.min_length - tol, l.max_length + tol, 0x3f); !v.ok())
    return v;
  for (int n = 0; n < 6; ++n)
    if (!(std::abs(s.rates(n)) <= l.max_rate))
      return {SampleFault::Rate, n, s.rates(n), l.max_rate};
  if (Verdict v = checkPose(l.envelope, s.position, s.quaternion); !v.ok()) return v;
  // The planner sends the lengths of its pose: anything else was not written by it.
  const Vector6d ik = legLengths(sensors_, poseOf(s.position, s.quaternion));
  if (Verdict v = worstDifference(ik, s.lengths, tol, SampleFault::Inconsistent); !v.ok()) return v;
  // Continuity only between two enabled setpoints close in time: a disabled planner follows
  // the estimate (noise, a jump at ENABLE is none), and after a silence the stream restarts.
  if (!gate_.continuous(s.meta) || !s.enable || !last_.enable) return {};
  // The interval: the arrival gap on this clock, or the sequence gap in lockstep, at least
  // one period (two setpoints delivered together were still planned a period apart).
  const double dt =
      std::max({l.period, 1e-9 * static_cast<double>(s.meta.arrival_ns - last_.meta.arrival_ns),
                static_cast<double>(s.meta.seq - last_.meta.seq) * l.period});
  if (Verdict v =
          worstDifference(s.lengths, last_.lengths, l.max_rate * dt + tol, SampleFault::Jump);
      !v.ok())
    return v;
  Verdict v = worstDifference(s.rates, last_.rates, l.max_acceleration * dt, SampleFault::Jump);
  if (!v.ok()) {
    // Reported as the acceleration it implies.
    v.fault = SampleFault::Acceleration;
    v.value /= dt;
    v.limit = l.max_acceleration;
  }
  return v;
}

Verdict SetpointChecker::check(const SetpointSample& s) noexcept {
  const Verdict v = judge(s);
  if (!v.ok()) {
    ++refused_;
    last_refusal_ = v;
    return v;
  }
  gate_.accept(s.meta);
  last_ = s;
  ++accepted_;
  return v;
}

// ------------------------------------------------------------------ platform state

void validate(const StateLimits& l) {
  validateStroke(l.min_length, l.max_length, "StateLimits");
  validateEnvelope(l.envelope, "StateLimits");
  if (!(l.length_margin >= 0) || !std::isfinite(l.length_margin))
    throw std::invalid_argument("StateLimits.length_margin (m) must be >= 0");
  detail::requirePositive(l.max_rate, "StateLimits.max_rate (m/s)");
  detail::requirePositive(l.consistency, "StateLimits.consistency (m)");
  detail::requirePositive(l.period, "StateLimits.period (s)");
  checkStreamLimits(l.stream, "StateLimits.stream.resync_after (s)");
}

StateChecker::StateChecker(const LegSet& sensors, const StateLimits& l)
    : sensors_(sensors), limits_((validate(l), l)), gate_(l.stream) {
  detail::requireLegs(sensors, "StateChecker sensors");
}

Verdict StateChecker::judge(const StateSample& s) const noexcept {
  const StateLimits& l = limits_;
  const bool same = gate_.any() && s.meta.seq == last_.meta.seq && s.valid == last_.valid &&
                    s.lengths == last_.lengths;
  if (Verdict v = gate_.check(s.meta, same); !v.ok()) return v;
  // An invalid estimate carries no pose to judge: the law refuses it (InvalidPose).
  if (!s.valid) return {};
  const double m = l.length_margin;
  if (Verdict v = checkLengths(s.lengths, l.min_length - m, l.max_length + m, 0x3f); !v.ok())
    return v;
  if (Verdict v = checkPose(l.envelope, s.position, s.quaternion); !v.ok()) return v;
  const Vector6d ik = legLengths(sensors_, poseOf(s.position, s.quaternion));
  if (Verdict v = worstDifference(ik, s.lengths, l.consistency, SampleFault::Inconsistent); !v.ok())
    return v;
  if (have_valid_ && s.meta.seq > last_valid_.seq) {
    const double dt = static_cast<double>(s.meta.seq - last_valid_.seq) * l.period;
    if (Verdict v = worstDifference(s.lengths, last_valid_lengths_, l.max_rate * dt + l.consistency,
                                    SampleFault::Jump);
        !v.ok())
      return v;
  }
  return {};
}

StateUse StateChecker::check(const StateSample& s) noexcept {
  const Verdict v = judge(s);
  if (!v.ok()) {
    ++refused_;
    last_refusal_ = v;
    return StateUse::Refused;
  }
  if (gate_.any() && s.meta.seq == last_.meta.seq && s.meta.writer == last_.meta.writer &&
      s.valid == last_.valid && s.lengths == last_.lengths)
    return StateUse::Resend;
  gate_.accept(s.meta);
  last_ = s;
  if (s.valid) {
    have_valid_ = true;
    last_valid_ = s.meta;
    last_valid_lengths_ = s.lengths;
  }
  return StateUse::Apply;
}

// ------------------------------------------------------------------ sensor lengths

void validate(const LengthLimits& l) {
  validateStroke(l.min_length, l.max_length, "LengthLimits");
  if (!(l.length_margin >= 0) || !std::isfinite(l.length_margin))
    throw std::invalid_argument("LengthLimits.length_margin (m) must be >= 0");
  checkStreamLimits(l.stream, "LengthLimits.stream.resync_after (s)");
}

LengthChecker::LengthChecker(const LengthLimits& l) : limits_((validate(l), l)), gate_(l.stream) {}

StateUse LengthChecker::check(const LengthSample& s) noexcept {
  const bool same = gate_.any() && s.meta.seq == last_.meta.seq && s.ok_mask == last_.ok_mask &&
                    s.lengths == last_.lengths;
  Verdict v = gate_.check(s.meta, same);
  if (v.ok())
    v = checkLengths(s.lengths, limits_.min_length - limits_.length_margin,
                     limits_.max_length + limits_.length_margin, s.ok_mask);
  if (!v.ok()) {
    ++refused_;
    last_refusal_ = v;
    return StateUse::Refused;
  }
  gate_.accept(s.meta);
  last_ = s;
  return StateUse::Apply;
}

}  // namespace hexapod::control
