#include "state_estimator.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod/dds/arrival.hpp"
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
  p.checks.min_length = g.limits.sensors.min_length;
  p.checks.max_length = g.limits.sensors.max_length;
  return p;
}

StateEstimator::StateEstimator(dds::Node& node, const dds::ServiceContext& ctx,
                               const StateEstimatorParams& params)
    : cycle_(params.estimator, &params.checks),
      health_(node, ctx.name, ctx.heartbeat_hz),
      out_(node.writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop)) {
  spdlog::info("state_estimator: geometry {} ({} sensors)", params.geometry_name,
               params.estimator.sensors.layout == SensorLayout::Similar ? "similar" : "general");
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for sensor lengths");
  // The reader last: its listener solves, so everything it uses exists first (a sample that
  // came during construction would be lost, and in lockstep the simulator waits for it).
  in_ = node.reader<msg::SensorLengths>(
      dds::topic::kSensorLengths, dds::qos::kLoop,
      [this](const msg::SensorLengths& s, const dds::fdds::SampleInfo& info) {
        onSensors(s, dds::writerId(info));
      });
}

StateEstimator::~StateEstimator() { stop(); }

void StateEstimator::stop() {
  // Closed first: when run() sees the stop, no listener call is running or will run.
  gate_.close();  // waits for a sample being solved; none after this
  stop_.request();
}

void StateEstimator::onSensors(const msg::SensorLengths& in, std::uint64_t writer) {
  const std::int64_t arrival = dds::steadyNs();
  gate_.run([&] {
    if (cycle_.accept(in, arrival, writer)) return solve(in);
    // Refused: counted; the first at once, then at most one line a second.
    const auto now = std::chrono::steady_clock::now();
    if (reported_refusals_ > 0 && now - last_refusal_log_ < std::chrono::seconds(1)) return;
    last_refusal_log_ = now;
    reported_refusals_ = cycle_.refused();
    spdlog::warn("state_estimator: {}", cycle_.reportRefusals());
  });
}

void StateEstimator::solve(const msg::SensorLengths& in) {
  msg::PlatformState& out = cycle_.onSample(in);
  out_->write(out);
  samples_.fetch_add(1, std::memory_order_relaxed);
  health_.cycle(!out.valid());
  const dds::HealthStatus h = cycle_.health();
  health_.set(h.state, h.reason, h.error_code, h.text);
  if (cycle_.reasonChanged()) spdlog::warn("invalid estimate: {}", cycle_.estimate().reason);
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
