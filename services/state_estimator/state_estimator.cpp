#include "state_estimator.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod/dds/arrival.hpp"
#include "state_estimator.pb.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hexapod::services {

namespace {

// 0 (unset): the default. Otherwise finite and >= 0 (the library checks the rest and its
// message is reported at the section).
double orDefault(double v, double def, const char* field, const TextProtoLocations& w) {
  w.check(std::isfinite(v) && v >= 0, std::string("cross_check.") + field, "must be >= 0");
  return v > 0 ? v : def;
}
int orDefault(std::uint32_t v, int def, const char* field, const TextProtoLocations& w) {
  w.check(v <= 100000, std::string("cross_check.") + field, "must be <= 100000");
  return v > 0 ? static_cast<int>(v) : def;
}

control::CrossCheckParams crossCheckParams(const config::SensorCrossCheckConfig& c,
                                           const HexapodGeometry& g, const TextProtoLocations& w) {
  control::CrossCheckParams p;
  p.actuators = g.actuators;
  p.sensors = g.sensors.legs;
  p.sample_period = orDefault(c.sample_period_s(), p.sample_period, "sample_period_s", w);
  const double k =
      orDefault(c.stiffness_n_per_m(), g.actuator_axial_stiffness, "stiffness_n_per_m", w);
  w.check(k > 0, "cross_check.stiffness_n_per_m", "missing here and in the geometry file");
  p.stiffness = k * orDefault(c.stiffness_scale(), 1.0, "stiffness_scale", w);
  p.reflected_mass = orDefault(c.reflected_mass_kg(), p.reflected_mass, "reflected_mass_kg", w);
  p.viscous_friction = orDefault(c.viscous_friction_n_s_per_m(), p.viscous_friction,
                                 "viscous_friction_n_s_per_m", w);
  p.coulomb_friction =
      orDefault(c.coulomb_friction_n(), p.coulomb_friction, "coulomb_friction_n", w);
  p.coulomb_velocity =
      orDefault(c.coulomb_velocity_m_per_s(), p.coulomb_velocity, "coulomb_velocity_m_per_s", w);
  p.damping = orDefault(c.damping_n_s_per_m(), p.damping, "damping_n_s_per_m", w);
  p.force_error = orDefault(c.force_error_n(), p.force_error, "force_error_n", w);
  p.force_bias = orDefault(c.force_bias_n(), p.force_bias, "force_bias_n", w);
  p.force_rms = orDefault(c.force_rms_n(), p.force_rms, "force_rms_n", w);
  p.force_step = orDefault(c.force_step_n(), p.force_step, "force_step_n", w);
  p.stiffness_tolerance =
      orDefault(c.stiffness_tolerance(), p.stiffness_tolerance, "stiffness_tolerance", w);
  p.encoder_resolution =
      orDefault(c.encoder_resolution_m(), p.encoder_resolution, "encoder_resolution_m", w);
  p.sensor_resolution =
      orDefault(c.sensor_resolution_m(), p.sensor_resolution, "sensor_resolution_m", w);
  p.sensor_noise = g.sensor_noise;
  p.instant_sigmas = orDefault(c.instant_sigmas(), p.instant_sigmas, "instant_sigmas", w);
  p.margin = orDefault(c.margin(), p.margin, "margin", w);
  p.min_threshold = orDefault(c.min_threshold_m(), p.min_threshold, "min_threshold_m", w);
  p.rms_window = orDefault(c.rms_window_samples(), p.rms_window, "rms_window_samples", w);
  p.bias_window = orDefault(c.bias_window_samples(), p.bias_window, "bias_window_samples", w);
  p.baseline_time = orDefault(c.baseline_time_s(), p.baseline_time, "baseline_time_s", w);
  p.learn_samples = orDefault(c.learn_samples(), p.learn_samples, "learn_samples", w);
  p.max_baseline = orDefault(c.max_baseline_m(), p.max_baseline, "max_baseline_m", w);
  p.settle_samples = orDefault(c.settle_samples(), p.settle_samples, "settle_samples", w);
  p.clear_samples = orDefault(c.clear_samples(), p.clear_samples, "clear_samples", w);
  p.feedback_timeout =
      orDefault(c.feedback_timeout_samples(), p.feedback_timeout, "feedback_timeout_samples", w);
  try {
    control::validate(p);
  } catch (const std::invalid_argument& e) {
    w.fail("cross_check", e.what());
  }
  return p;
}

}  // namespace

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
  // The sensor bars' and mounts' expansion (geometry file `thermal`): corrected from the
  // temperatures measured with each sample unless switched off.
  e.thermal = g.thermal;
  p.thermal_correction = !m.ignore_temperatures();
  p.checks.min_length = g.limits.sensors.min_length;
  p.checks.max_length = g.limits.sensors.max_length;
  if (m.has_cross_check() && m.cross_check().enabled())
    p.cross_check = crossCheckParams(m.cross_check(), g, f.where);
  return p;
}

StateEstimator::StateEstimator(dds::Node& node, const dds::ServiceContext& ctx,
                               const StateEstimatorParams& params)
    : cycle_(params.estimator, &params.checks, params.cross_check),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      out_(node.writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop)) {
  spdlog::info("state_estimator: geometry {} ({} sensors)", params.geometry_name,
               params.estimator.sensors.layout == SensorLayout::Similar ? "similar" : "general");
  cycle_.setThermalCorrection(params.thermal_correction);
  spdlog::info(
      "state_estimator: thermal correction {} (bar expansion {:.3g} 1/K, mounts {:.3g} 1/K)",
      params.thermal_correction ? "from the measured temperatures" : "off",
      params.estimator.thermal.sensor_bar_expansion,
      params.estimator.thermal.sensor_mount_expansion);
  if (params.cross_check)
    spdlog::info("state_estimator: sensor cross-check on (actuator stiffness {:.3g} N/m)",
                 params.cross_check->stiffness);
  else
    spdlog::warn("state_estimator: sensor cross-check off by configuration");
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for sensor lengths");
  // Before the sensor reader: the first sample may already find a feedback.
  feedback_in_ = node.reader<msg::ActuatorFeedback>(
      dds::topic::kActuatorFeedback, dds::qos::kLoop,
      [this](const msg::ActuatorFeedback& f, const dds::fdds::SampleInfo&) {
        feedback_box_.put(f);
      });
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
  const bool have_feedback = feedback_box_.latest(feedback_);
  msg::PlatformState& out = cycle_.onSample(in, have_feedback ? &feedback_ : nullptr);
  out_->write(out);
  samples_.fetch_add(1, std::memory_order_relaxed);
  health_.cycle(!out.valid());
  const dds::HealthStatus h = cycle_.health();
  health_.set(h.state, h.reason, h.error_code, h.text);
  if (cycle_.reasonChanged()) spdlog::warn("invalid estimate: {}", cycle_.reason());
  if (cycle_.correcting() != correcting_) {
    correcting_ = cycle_.correcting();
    spdlog::info("state_estimator: thermal correction of the sensor readings {}",
                 correcting_ ? "started (temperatures measured)" : "stopped (no temperatures)");
  }
}

void StateEstimator::run() {
  std::uint64_t seen = samples_.load();
  while (!stop_.waitFor(std::chrono::milliseconds(100))) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    const std::uint64_t n = samples_.load();
    if (n == seen)
      health_.set(msg::STATE_STANDBY, msg::REASON_INPUT_MISSING, 1, "no sensor lengths");
    seen = n;
  }
}

}  // namespace hexapod::services
