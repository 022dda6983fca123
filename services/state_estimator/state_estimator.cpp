#include "state_estimator.hpp"

#include "hexapod/kinematics/inverse.hpp"
#include "state_estimator.pb.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

namespace hexapod::services {

StateEstimatorParams loadStateEstimatorConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::StateEstimatorConfig>(args.config_file);
  const auto& m = f.message;
  ctx = dds::resolveContext("state_estimator", args, m.common(), f.where);
  StateEstimatorParams p;
  f.where.check(!m.geometry_file().empty(), "geometry_file", "missing");
  p.geometry = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  p.max_residual_m = m.max_residual_m();
  f.where.check(p.max_residual_m > 0 && std::isfinite(p.max_residual_m), "max_residual_m", "must be > 0");
  p.max_condition = m.max_condition();
  f.where.check(p.max_condition > 1 && std::isfinite(p.max_condition), "max_condition", "must be > 1");
  p.max_position_uncertainty_m = m.max_position_uncertainty_m();
  f.where.check(p.max_position_uncertainty_m >= 0, "max_position_uncertainty_m", "must be >= 0");
  return p;
}

Estimator::Estimator(const StateEstimatorParams& p) : params_(p), fk_(p.geometry.sensors, p.geometry.workspace) {}

void Estimator::estimate(const msg::SensorLengths& in, msg::PlatformState& out) {
  out.header().source_time_ns(in.header().source_time_ns());
  out.header().source_seq(in.header().source_seq());
  out.sensor_lengths_m(in.length_m());
  out.valid(false);
  out.source(msg::ESTIMATE_NONE);
  out.residual_m(0);
  out.condition(0);
  char reason[120] = "";
  if (!in.all_ok()) {
    int n = 0;
    while (n < 5 && in.status()[n] == msg::CHANNEL_OK) ++n;
    std::snprintf(reason, sizeof reason, "sensor channel %d status %d", n + 1, static_cast<int>(in.status()[n]));
    out.reason(reason);
    return;  // keep the prior: a dropped channel does not make the last pose wrong
  }
  Vector6d L;
  for (int n = 0; n < 6; ++n) L(n) = in.length_m()[n];
  const bool tracked = prior_.has_value();
  FkResult r = fk_.solve(L, prior_);
  if (!r.ok()) {
    std::snprintf(reason, sizeof reason, "forward kinematics: %s", r.error.substr(0, 90).c_str());
    out.reason(reason);
    prior_.reset();
    return;
  }
  const FkSolution& s = r.solutions[static_cast<std::size_t>(r.selected)];
  out.residual_m(s.residual);
  out.condition(r.condition);
  const Pose& pose = s.pose;
  out.pose().position_m({pose.position.x(), pose.position.y(), pose.position.z()});
  out.pose().quaternion({pose.rotation.w(), pose.rotation.x(), pose.rotation.y(), pose.rotation.z()});
  out.source(tracked ? msg::ESTIMATE_TRACKED : msg::ESTIMATE_GLOBAL);
  if (s.residual > params_.max_residual_m) {
    std::snprintf(reason, sizeof reason, "residual %.3g m > max %.3g m", s.residual, params_.max_residual_m);
    prior_.reset();
  } else if (!(r.condition <= params_.max_condition)) {
    std::snprintf(reason, sizeof reason,
                  "sensor layout ill-conditioned here: cond %.3g > max %.3g (cannot meet accuracy)",
                  r.condition, params_.max_condition);
    prior_ = pose;  // the pose is right, but not trusted enough to control on
  } else {
    prior_ = pose;
    out.valid(true);
  }
  if (out.valid() && params_.max_position_uncertainty_m > 0) {
    // sigma_pose ~ noise * ||J^-1|| (largest singular value of the inverse)
    const Matrix6d J = lengthJacobian(params_.geometry.sensors.legs, pose);
    Eigen::JacobiSVD<Matrix6d> svd(J);
    const double smin = svd.singularValues()(5);
    const double u = smin > 0 ? params_.geometry.sensor_noise / smin : INFINITY;
    if (u > params_.max_position_uncertainty_m) {
      std::snprintf(reason, sizeof reason, "pose uncertainty %.3g m > required %.3g m (sensor layout)", u,
                    params_.max_position_uncertainty_m);
      out.valid(false);
    }
  }
  out.reason(reason);
}

StateEstimator::StateEstimator(dds::Node& node, const dds::ServiceContext& ctx, const StateEstimatorParams& params)
    : estimator_(params),
      health_(node, ctx.name, ctx.heartbeat_hz),
      in_(node.reader<msg::SensorLengths>(dds::topic::kSensorLengths, dds::qos::kLoop,
                                          [this](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) { box_.put(s); })),
      out_(node.writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop)) {
  spdlog::info("state_estimator: geometry {} ({} sensors)", params.geometry.name,
               params.geometry.sensors.layout == SensorLayout::Similar ? "similar" : "general");
  health_.set(msg::STATE_STANDBY, 0, "waiting for sensor lengths");
}

void StateEstimator::stop() {
  stop_.request();
  box_.interrupt();
}

void StateEstimator::run() {
  std::uint64_t seen = 0;
  msg::SensorLengths in;
  msg::PlatformState out;
  std::string last_reason;
  while (!stop_.requested()) {
    if (!box_.waitNewer(seen, in, std::chrono::steady_clock::now() + std::chrono::milliseconds(100))) {
      if (!stop_.requested()) health_.set(msg::STATE_STANDBY, 1, "no sensor lengths");
      continue;
    }
    estimator_.estimate(in, out);
    out_->write(out);
    health_.cycle(!out.valid());
    const std::string reason = out.reason().to_string();
    if (out.valid()) {
      health_.set(msg::STATE_ENABLED, 0, "");
    } else {
      health_.set(msg::STATE_DISABLED, 2, reason);
      if (reason != last_reason) spdlog::warn("invalid estimate: {}", reason);
    }
    last_reason = reason;
  }
}

}  // namespace hexapod::services
