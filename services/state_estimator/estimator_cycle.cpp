#include "estimator_cycle.hpp"

#include <fmt/format.h>

namespace hexapod::services {

void toPlatformState(const msg::SensorLengths& in, const control::PoseEstimate& e,
                     msg::PlatformState& out) {
  out.header().source_time_ns(in.header().source_time_ns());
  out.header().source_seq(in.header().source_seq());
  out.sensor_lengths_m(in.length_m());
  out.valid(e.valid);
  out.source(static_cast<msg::EstimateSource>(e.source));
  out.residual_m(e.residual);
  out.condition(e.condition);
  if (e.source != control::EstimateSource::None) {
    out.pose().position_m({e.pose.position.x(), e.pose.position.y(), e.pose.position.z()});
    out.pose().quaternion(
        {e.pose.rotation.w(), e.pose.rotation.x(), e.pose.rotation.y(), e.pose.rotation.z()});
  }
  // A bounded IDL string is a fixed_string<120> in fastddsgen 2.3 output (a char array, cut
  // at its bound): copying the text every sample allocates nothing.
  out.reason(e.reason);
}

namespace {
control::LengthLimits streamOnly() {
  control::LengthLimits l;
  l.min_length = 1e-9;
  l.max_length = 1e9;
  return l;
}
}  // namespace

bool EstimatorCycle::accept(const msg::SensorLengths& in, std::int64_t arrival_ns,
                            std::uint64_t writer) {
  control::LengthSample c;
  c.meta = {in.header().source_seq(), writer, arrival_ns};
  for (int n = 0; n < 6; ++n) {
    c.lengths(n) = in.length_m()[n];
    if (in.status()[n] == msg::CHANNEL_OK) c.ok_mask |= static_cast<std::uint8_t>(1u << n);
  }
  return checker_.check(c) != control::StateUse::Refused;
}

const char* EstimatorCycle::reportRefusals() noexcept {
  char why[112];
  control::describe(checker_.lastRefusal(), why, sizeof why);
  const auto r = fmt::format_to_n(refusal_text_, sizeof refusal_text_ - 1,
                                  "refused {} sensor samples; last: {}", checker_.refused(), why);
  *r.out = '\0';
  return refusal_text_;
}

control::DriveSample toDriveSample(const msg::ActuatorFeedback& fb) noexcept {
  control::DriveSample d;
  d.seq = fb.motor_seq();
  for (int n = 0; n < 6; ++n) {
    d.motor_position(n) = fb.motor_position_m()[static_cast<std::size_t>(n)];
    d.force(n) = fb.force_n()[static_cast<std::size_t>(n)];
  }
  d.brake = fb.brake_engaged();
  return d;
}

EstimatorCycle::EstimatorCycle(const control::EstimatorParams& p,
                               const control::LengthLimits* checks,
                               const std::optional<control::CrossCheckParams>& check)
    : estimator_(p), checker_(checks ? *checks : streamOnly()) {
  if (check) check_.emplace(*check);
}

msg::PlatformState& EstimatorCycle::onSample(const msg::SensorLengths& in,
                                             const msg::ActuatorFeedback* feedback) {
  Vector6d L;
  std::array<int, 6> status{};
  for (int n = 0; n < 6; ++n) {
    L(n) = in.length_m()[n];
    status[static_cast<std::size_t>(n)] = static_cast<int>(in.status()[n]);
  }
  if (thermal_correction_ && in.temperatures_measured()) {
    Vector6d bars;
    for (int n = 0; n < 6; ++n) bars(n) = in.bar_temperature_k()[n];
    estimator_.setTemperatures(bars, in.structure_temperature_k());
  } else if (estimator_.correcting()) {
    estimator_.clearTemperatures();
  }
  const control::PoseEstimate& e = estimator_.estimate(L, status);
  toPlatformState(in, e, out_);
  if (estimator_.correcting()) {  // the lengths FK used: what the controller closes on
    const Vector6d& c = estimator_.correctedLengths();
    for (int n = 0; n < 6; ++n) out_.sensor_lengths_m()[n] = c(n);
  }
  bool refused = false;
  int check_channel = 0;
  if (check_) {
    if (e.source != control::EstimateSource::None)
      check_->addPose(in.header().source_seq(), e.pose);
    if (feedback) check_->onFeedback(toDriveSample(*feedback));
    check_->tick();
    const control::CrossCheckResult& c = check_->result();
    const bool armed = c.state == control::CrossCheckState::Armed;
    for (int n = 0; n < 6; ++n) {
      out_.check_residual_m()[static_cast<std::size_t>(n)] = armed ? c.residual(n) : 0.0;
      out_.check_threshold_m()[static_cast<std::size_t>(n)] = armed ? c.instant(n) : 0.0;
    }
    if (c.tripped) {
      check_channel = c.channel;
      // A pose the estimator trusts, but a channel disagrees with the actuators: refused. An
      // invalid estimate keeps its own reason (a dropped channel says so itself).
      if (e.valid) {
        refused = true;
        out_.valid(false);
        out_.reason(c.text);
      }
    }
  }
  reason_changed_ =
      (!e.valid && (e.reason_code != last_.reason_code || e.channel != last_.channel ||
                    e.channel_status != last_.channel_status || e.fk_error != last_.fk_error)) ||
      (refused && (!refused_ || check_channel != last_check_channel_));
  last_.reason_code = e.reason_code;
  last_.channel = e.channel;
  last_.channel_status = e.channel_status;
  last_.fk_error = e.fk_error;
  last_check_channel_ = check_channel;
  refused_ = refused;
  return out_;
}

const char* EstimatorCycle::reason() const noexcept {
  return refused_ ? check_->result().text : estimator_.last().reason;
}

dds::HealthStatus EstimatorCycle::health() const noexcept {
  const control::PoseEstimate& e = estimator_.last();
  // The texts are the estimator's and the check's, rewritten only when their reason changes.
  if (refused_) return {msg::STATE_DISABLED, msg::REASON_SENSOR_CHANNEL, 2, check_->result().text};
  if (!e.valid) return {msg::STATE_DISABLED, msg::REASON_POSE_INVALID, 2, e.reason};
  // Valid: the refusal count when samples were refused, else whether the cross-check is
  // armed, or why not (off, waiting, ...).
  if (refusal_text_[0] != '\0') return {msg::STATE_ENABLED, msg::REASON_NONE, 0, refusal_text_};
  if (!check_) return {msg::STATE_ENABLED, msg::REASON_NONE, 0, "cross-check off by configuration"};
  return {msg::STATE_ENABLED, msg::REASON_NONE, 0, check_->result().text};
}

}  // namespace hexapod::services
