#include "state_estimator.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "state_estimator.pb.h"

#include <spdlog/spdlog.h>

#include <cmath>

namespace hexapod::services {

StateEstimatorParams loadStateEstimatorConfig(const dds::ServiceArgs& args,
                                              dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::StateEstimatorConfig>(args.config_file);
  const auto& m = f.message;
  ctx = dds::resolveContext("state_estimator", args, m.common(), f.where);
  StateEstimatorParams p;
  f.where.check(!m.geometry_file().empty(), "geometry_file", "missing");
  const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  p.geometry_name = g.name;
  auto& e = p.estimator;
  e.sensors = g.sensors;
  e.workspace = g.workspace;
  e.sensor_noise = g.sensor_noise;
  e.max_residual = m.max_residual_m();
  f.where.check(e.max_residual > 0 && std::isfinite(e.max_residual), "max_residual_m",
                "must be > 0");
  e.max_condition = m.max_condition();
  f.where.check(e.max_condition > 1 && std::isfinite(e.max_condition), "max_condition",
                "must be > 1");
  e.max_position_uncertainty = m.max_position_uncertainty_m();
  f.where.check(e.max_position_uncertainty >= 0 && std::isfinite(e.max_position_uncertainty),
                "max_position_uncertainty_m", "must be >= 0");
  return p;
}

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
  out.reason(e.reason);
}

StateEstimator::StateEstimator(dds::Node& node, const dds::ServiceContext& ctx,
                               const StateEstimatorParams& params)
    : estimator_(params.estimator),
      health_(node, ctx.name, ctx.heartbeat_hz),
      out_(node.writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop)) {
  spdlog::info("state_estimator: geometry {} ({} sensors)", params.geometry_name,
               params.estimator.sensors.layout == SensorLayout::Similar ? "similar" : "general");
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for sensor lengths");
  // The reader last: its listener solves, so everything it uses exists first (a sample that
  // came during construction would be lost, and in lockstep the simulator waits for it).
  in_ = node.reader<msg::SensorLengths>(
      dds::topic::kSensorLengths, dds::qos::kLoop,
      [this](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) { onSensors(s); });
}

StateEstimator::~StateEstimator() { stop(); }

void StateEstimator::stop() {
  // Closed first: when run() sees the stop, no listener call is running or will run.
  gate_.close();  // waits for a sample being solved; none after this
  stop_.request();
}

void StateEstimator::onSensors(const msg::SensorLengths& in) {
  gate_.run([&] { solve(in); });
}

void StateEstimator::solve(const msg::SensorLengths& in) {
  Vector6d L;
  std::array<int, 6> status{};
  for (int n = 0; n < 6; ++n) {
    L(n) = in.length_m()[n];
    status[static_cast<std::size_t>(n)] = static_cast<int>(in.status()[n]);
  }
  const control::PoseEstimate& e = estimator_.estimate(L, status);
  toPlatformState(in, e, out_msg_);
  out_->write(out_msg_);
  samples_.fetch_add(1, std::memory_order_relaxed);
  health_.cycle(!e.valid);
  // The reason text is the estimator's, rewritten only when the reason changes.
  if (e.valid) {
    health_.set(msg::STATE_ENABLED, msg::REASON_NONE);
  } else {
    health_.set(msg::STATE_DISABLED, msg::REASON_POSE_INVALID, 2, e.reason);
    const bool changed = e.reason_code != last_.reason_code || e.channel != last_.channel ||
                         e.channel_status != last_.channel_status || e.fk_error != last_.fk_error;
    if (changed) spdlog::warn("invalid estimate: {}", e.reason);
  }
  last_.reason_code = e.reason_code;
  last_.channel = e.channel;
  last_.channel_status = e.channel_status;
  last_.fk_error = e.fk_error;
}

void StateEstimator::run() {
  std::uint64_t seen = samples_.load();
  while (!stop_.waitFor(std::chrono::milliseconds(100))) {
    const std::uint64_t n = samples_.load();
    if (n == seen)
      health_.set(msg::STATE_STANDBY, msg::REASON_INPUT_MISSING, 1, "no sensor lengths");
    seen = n;
  }
}

}  // namespace hexapod::services
