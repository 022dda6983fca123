#include "controller.hpp"

#include "controller.pb.h"
#include "hexapod/dds/arrival.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace hexapod::services {

namespace {
// Lockstep: how long (wall clock) a state waits for the setpoint of its sample.
constexpr std::chrono::nanoseconds kLockstepSetpointWait = std::chrono::milliseconds(20);

double orDefault(double v, double d) { return v == 0 ? d : v; }

/// The checks of every Setpoint and PlatformState from the geometry and `loop_checks`
/// (docs/control.md, "Loop-sample checks").
void loopChecks(const config::ControllerConfig& m, const TextProtoLocations& w,
                const HexapodGeometry& g, const control::DecoupledParams& d, ControllerParams& p) {
  const auto& lc = m.loop_checks();
  for (const auto& [v, name] :
       {std::pair{lc.max_sensor_rate_mps(), "loop_checks.max_sensor_rate_mps"},
        std::pair{lc.max_sensor_acceleration_mps2(), "loop_checks.max_sensor_acceleration_mps2"},
        std::pair{lc.workspace_margin_m(), "loop_checks.workspace_margin_m"},
        std::pair{lc.workspace_margin_rad(), "loop_checks.workspace_margin_rad"}})
    w.check(std::isfinite(v) && v >= 0, name, "must be finite and > 0 (0: the default)");
  control::PoseEnvelope e;
  e.workspace = g.workspace;
  e.pivot_lever = g.pivot.norm();
  e.translation_margin = orDefault(lc.workspace_margin_m(), 1e-3);
  e.rotation_margin = orDefault(lc.workspace_margin_rad(), 1e-3);
  auto& s = p.setpoint_checks;
  s.min_length = g.limits.sensors.min_length;
  s.max_length = g.limits.sensors.max_length;
  s.envelope = e;
  s.max_rate = orDefault(lc.max_sensor_rate_mps(), 0.05);
  s.max_acceleration = orDefault(lc.max_sensor_acceleration_mps2(), 0.25);
  s.period = p.period_s;
  // A stream silent for its timeout starts afresh (a restarted sender is heard again).
  s.stream.resync_after = d.setpoint_timeout;
  auto& t = p.state_checks;
  t.min_length = s.min_length;
  t.max_length = s.max_length;
  t.envelope = e;
  t.max_rate = s.max_rate;
  t.period = p.period_s;
  t.stream.resync_after = d.sensor_timeout;
}

}  // namespace

ControllerParams loadControllerConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::ControllerConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("controller", args, m.common(), w);
  w.check(!m.geometry_file().empty(), "geometry_file", "missing");
  const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  ControllerParams p;
  auto& d = p.law;
  d.sensors = g.sensors.legs;
  d.actuators = g.actuators;
  d.payload = g.payload;
  w.check(std::isfinite(m.elevation_rad()) && m.elevation_rad() >= 0 &&
              m.elevation_rad() <= M_PI / 2 + 1e-9,
          "elevation_rad", "must be within 0..pi/2");
  d.gravity = gravityAtElevation(m.elevation_rad());
  p.elevation = m.elevation_rad();
  if (!m.telescope().ignore_telescope_state()) {
    const auto& t = m.telescope();
    control::TelescopeFollowerParams fp;
    fp.initial_elevation = m.elevation_rad();
    for (const auto& [v, name] :
         {std::pair{t.stale_after_s(), "telescope.stale_after_s"},
          std::pair{t.max_extrapolation_s(), "telescope.max_extrapolation_s"},
          std::pair{t.max_rate_rad_per_s(), "telescope.max_rate_rad_per_s"}})
      w.check(std::isfinite(v) && v >= 0, name, "must be finite and > 0 (0: the default)");
    if (t.stale_after_s() > 0) fp.stale_after = t.stale_after_s();
    if (t.max_extrapolation_s() > 0) fp.max_extrapolation = t.max_extrapolation_s();
    if (t.max_rate_rad_per_s() > 0) fp.max_rate = t.max_rate_rad_per_s();
    p.telescope = fp;
  }
  d.gravity_feed_forward = m.gravity_feed_forward();
  // One gain block per law; the unused one must be absent so that a file never carries gains
  // that silently do nothing.
  d.inertia_weighting = m.inertia_weighting();
  if (d.inertia_weighting) {
    w.check(m.has_weighted_pid(), "weighted_pid", "missing (inertia_weighting: true needs it)");
    w.check(!m.has_pid(), "pid",
            "not used with inertia_weighting: true (gains go in weighted_pid)");
    const auto& g6 = m.weighted_pid();
    w.check(g6.kp_per_s2() > 0, "weighted_pid.kp_per_s2", "must be > 0");
    w.check(g6.ki_per_s3() >= 0, "weighted_pid.ki_per_s3", "must be >= 0");
    w.check(g6.kd_per_s() >= 0, "weighted_pid.kd_per_s", "must be >= 0");
    w.check(g6.output_limit_m_per_s2() > 0, "weighted_pid.output_limit_m_per_s2", "must be > 0");
    w.check(g6.integral_limit_m_per_s2() > 0, "weighted_pid.integral_limit_m_per_s2",
            "must be > 0");
    w.check(g6.derivative_time_constant_s() >= 0, "weighted_pid.derivative_time_constant_s",
            "must be >= 0");
    w.check(g6.tracking_time_s() >= 0, "weighted_pid.tracking_time_s", "must be >= 0");
    d.pid.kp.setConstant(g6.kp_per_s2());
    d.pid.ki.setConstant(g6.ki_per_s3());
    d.pid.kd.setConstant(g6.kd_per_s());
    d.pid.output_limit.setConstant(g6.output_limit_m_per_s2());
    d.pid.integral_limit.setConstant(g6.integral_limit_m_per_s2());
    if (g6.derivative_time_constant_s() > 0)
      d.pid.derivative_time_constant = g6.derivative_time_constant_s();
    if (g6.tracking_time_s() > 0) d.pid.tracking_time = g6.tracking_time_s();
  } else {
    w.check(m.has_pid(), "pid", "missing (the plain law needs it)");
    w.check(!m.has_weighted_pid(), "weighted_pid", "only used with inertia_weighting: true");
    const auto& g6 = m.pid();
    w.check(g6.kp_n_per_m() > 0, "pid.kp_n_per_m", "must be > 0");
    w.check(g6.ki_n_per_m_s() >= 0, "pid.ki_n_per_m_s", "must be >= 0");
    w.check(g6.kd_n_s_per_m() >= 0, "pid.kd_n_s_per_m", "must be >= 0");
    w.check(g6.output_limit_n() > 0, "pid.output_limit_n", "must be > 0");
    w.check(g6.integral_limit_n() > 0, "pid.integral_limit_n", "must be > 0");
    d.pid.kp.setConstant(g6.kp_n_per_m());
    d.pid.ki.setConstant(g6.ki_n_per_m_s());
    d.pid.kd.setConstant(g6.kd_n_s_per_m());
    d.pid.output_limit.setConstant(g6.output_limit_n());
    d.pid.integral_limit.setConstant(g6.integral_limit_n());
    if (g6.derivative_time_constant_s() > 0)
      d.pid.derivative_time_constant = g6.derivative_time_constant_s();
    if (g6.tracking_time_s() > 0) d.pid.tracking_time = g6.tracking_time_s();
  }
  d.pid.anti_windup = control::AntiWindup::BackCalculation;
  w.check(m.force_limit_n() > 0, "force_limit_n", "must be > 0");
  d.force_limit.setConstant(m.force_limit_n());
  const bool lockstep = ctx.clock == dds::ClockMode::Lockstep;
  // Every watchdog of the loop at most 5 ms (issue 13); lockstep has its own.
  w.check(m.state_timeout_ms() >= 1 && m.state_timeout_ms() <= 5, "state_timeout_ms",
          "must be within 1..5 ms");
  w.check(m.setpoint_timeout_ms() >= 1 && m.setpoint_timeout_ms() <= 5, "setpoint_timeout_ms",
          "must be within 1..5 ms");
  if (lockstep)
    w.check(m.lockstep_timeout_ms() >= 1, "lockstep_timeout_ms", "must be >= 1 ms in lockstep");
  d.sensor_timeout = 1e-3 * (lockstep ? m.lockstep_timeout_ms() : m.state_timeout_ms());
  d.setpoint_timeout = 1e-3 * (lockstep ? m.lockstep_timeout_ms() : m.setpoint_timeout_ms());
  p.supervisor.state_timeout = d.sensor_timeout;
  p.supervisor.setpoint_timeout = d.setpoint_timeout;
  w.check(m.max_following_error_m() > 0, "max_following_error_m", "must be > 0");
  d.max_following_error = m.max_following_error_m();
  p.check_period_ms = m.check_period_ms() == 0 ? 0.5 : m.check_period_ms();
  w.check(p.check_period_ms >= 0.05 && p.check_period_ms <= 10, "check_period_ms",
          "must be within 0.05..10 ms");
  p.period_s = m.period_s() == 0 ? 1e-3 : m.period_s();
  p.supervisor.stale_fault_after =
      1e-3 * (m.stale_fault_after_ms() == 0 ? 50.0 : m.stale_fault_after_ms());
  w.check(p.supervisor.stale_fault_after >= 1e-3 && p.supervisor.stale_fault_after <= 10.0,
          "stale_fault_after_ms", "must be within 1..10000 ms");
  if (m.has_friction_feed_forward()) {
    const auto& ff = m.friction_feed_forward();
    auto& o = d.friction_feed_forward;
    w.check(std::isfinite(ff.viscous_n_s_per_m()) && ff.viscous_n_s_per_m() >= 0,
            "friction_feed_forward.viscous_n_s_per_m", "must be finite and >= 0");
    w.check(std::isfinite(ff.coulomb_n()) && ff.coulomb_n() >= 0, "friction_feed_forward.coulomb_n",
            "must be finite and >= 0");
    w.check(std::isfinite(ff.coulomb_velocity_mps()) && ff.coulomb_velocity_mps() > 0,
            "friction_feed_forward.coulomb_velocity_mps", "must be finite and > 0 (e.g. 0.001)");
    w.check(std::isfinite(ff.reflected_mass_kg()) && ff.reflected_mass_kg() >= 0,
            "friction_feed_forward.reflected_mass_kg", "must be finite and >= 0");
    // Without an acceleration on the Setpoint topic an inertial term would silently do nothing.
    w.check(ff.reflected_mass_kg() == 0, "friction_feed_forward.reflected_mass_kg",
            "must be 0: the Setpoint topic carries no acceleration");
    o.enabled = ff.enabled();
    o.viscous = ff.viscous_n_s_per_m();
    o.coulomb = ff.coulomb_n();
    o.coulomb_velocity = ff.coulomb_velocity_mps();
  }
  loopChecks(m, w, g, d, p);
  d.nominal_dt = p.period_s;
  d.pid.dt_max = std::max(d.pid.dt_max, 5 * p.period_s);
  try {
    control::validate(d);
  } catch (const std::invalid_argument& e) {
    w.fail(d.inertia_weighting ? "weighted_pid" : "pid", e.what());
  }
  try {
    control::validate(p.setpoint_checks);
    control::validate(p.state_checks);
  } catch (const std::invalid_argument& e) {
    w.fail("loop_checks", e.what());
  }
  return p;
}

Controller::Controller(dds::Node& node, const dds::ServiceContext& ctx,
                       const ControllerParams& params)
    : params_(params),
      core_(params, ctx.clock == dds::ClockMode::Lockstep),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      out_(node.writer<msg::ActuatorCommand>(dds::topic::kActuatorCommand, dds::qos::kLoop)) {
  spdlog::info("controller: {} law, kd {:g}",
               params.law.inertia_weighting ? "inertia-weighted" : "plain", params.law.pid.kd(0));
  const auto& ff = params.law.friction_feed_forward;
  if (ff.enabled)
    spdlog::info(
        "controller: friction feed-forward viscous {:g} N s/m, Coulomb {:g} N over {:g} m/s",
        ff.viscous, ff.coulomb, ff.coulomb_velocity);
  else
    spdlog::info("controller: friction feed-forward off");
  if (params.telescope)
    spdlog::info(
        "controller: gravity feed-forward follows hexapod/TelescopeState (from {:.2f} deg, at "
        "most {:.3g} rad/s; held after {:.2f} s without a sample)",
        params.telescope->initial_elevation * 180 / M_PI, params.telescope->max_rate,
        params.telescope->stale_after);
  else
    spdlog::info(
        "controller: gravity feed-forward at the fixed elevation_rad (telescope state "
        "ignored)");
  spdlog::info(
      "controller: state timeout {:.1f} ms, setpoint timeout {:.1f} ms, check every {:.2f} ms",
      1e3 * params.law.sensor_timeout, 1e3 * params.law.setpoint_timeout, params.check_period_ms);
  health_.set(msg::STATE_DISABLED, msg::REASON_WAITING_FOR_INPUT, 0,
              "waiting for platform state and setpoint");
  // Readers last: their listeners run the law, so everything it uses exists first (a sample
  // that came during construction would be lost, and in lockstep the simulator waits for it).
  // Each setpoint is checked as it arrives (under the gate, serialised with the law): only a
  // good one replaces the one in use.
  setpoint_in_ =
      node.reader<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop,
                                 [this](const msg::Setpoint& s, const dds::fdds::SampleInfo& info) {
                                   const std::int64_t arrival = dds::steadyNs();
                                   gate_.run([&] {
                                     core_.onSetpoint(s, arrival, dds::writerId(info));
                                     if (pending_ && !core_.setpointBehind()) {
                                       pending_ = false;
                                       cycle(true);
                                     }
                                   });
                                 });
  // The latest feedback's latched actuator fault, taken under the gate like the setpoints.
  feedback_in_ = node.reader<msg::ActuatorFeedback>(
      dds::topic::kActuatorFeedback, dds::qos::kLoop,
      [this](const msg::ActuatorFeedback& f, const dds::fdds::SampleInfo&) {
        gate_.run([&] { core_.onFeedback(f); });
      });
  if (params.telescope)
    telescope_in_ = node.reader<msg::TelescopeState>(
        dds::topic::kTelescopeState, dds::qos::kTelescope,
        [this](const msg::TelescopeState& s, const dds::fdds::SampleInfo&) {
          const std::int64_t arrival = dds::steadyNs();
          gate_.run([&] { core_.onTelescope(s, arrival); });
        });
  state_in_ = node.reader<msg::PlatformState>(
      dds::topic::kPlatformState, dds::qos::kLoop,
      [this](const msg::PlatformState& s, const dds::fdds::SampleInfo& info) {
        onState(s, dds::writerId(info));
      });
}

Controller::~Controller() { stop(); }

void Controller::stop() {
  // Closed first: when run() sees the stop, no listener call is running or will run.
  gate_.close();  // waits for a cycle in progress; none after this
  stop_.request();
}

void Controller::onState(const msg::PlatformState& s, std::uint64_t writer) {
  const std::int64_t arrival = dds::steadyNs();  // before waiting for the gate
  gate_.run([&] {
    switch (core_.onState(s, arrival, writer)) {
      case control::StateUse::Apply:
        if (core_.setpointBehind()) {  // lockstep: wait for the setpoint of this sample
          if (pending_) return;        // still the one before: it goes on waiting
          pending_ = true;
          pending_since_ns_ = arrival;
          return;
        }
        pending_ = false;
        return cycle(true);
      case control::StateUse::Resend:
        // The lockstep simulator re-sent a step nobody answered: the same answer again.
        if (core_.states() > 0) out_->write(core_.lastCommand());
        return;
      case control::StateUse::Refused:
        return;  // counted; the timer brakes if no good state follows
    }
  });
}

void Controller::logRefusal(const ControllerStep& step) {
  if (step.refusal_log) spdlog::warn("controller: {}", step.refusal_log);
}

void Controller::cycle(bool fresh_state) {
  const ControllerStep step = core_.cycle(dds::steadyNs(), fresh_state);
  logRefusal(step);
  if (step.edge)
    spdlog::info("{} -> {}", control::toString(step.edge_from), control::toString(step.edge_to));
  if (!step.command) return;
  if (step.faulted) spdlog::warn("safe state: {}", control::toString(core_.law().fault()));
  out_->write(*step.command);
  if (fresh_state) health_.cycle(false);
  const dds::HealthStatus h = core_.health();
  health_.set(h.state, h.reason, h.error_code, h.text);
}

void Controller::run() {
  const auto check =
      std::chrono::nanoseconds(static_cast<long long>(params_.check_period_ms * 1e6));
  while (true) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    // Sleep until something can next go stale: while the loop runs every cycle happens on the
    // listener thread and this timer wakes about once per state_timeout (each arrival moves
    // the deadline on); while an input is stale or missing it wakes every check_period and
    // commands BRAKE (cycle(false)).
    std::chrono::nanoseconds wait = check;
    std::uint64_t seen = 0;
    gate_.run([&] {
      const std::int64_t now = dds::steadyNs();
      wait = core_.nextCheck(check, now);
      if (pending_)
        wait = std::min<std::chrono::nanoseconds>(
            wait, std::max<std::chrono::nanoseconds>(
                      std::chrono::nanoseconds(0),
                      kLockstepSetpointWait - std::chrono::nanoseconds(now - pending_since_ns_)));
      seen = core_.states();
    });
    if (stop_.waitFor(wait)) break;
    gate_.run([&] {
      if (pending_ &&
          std::chrono::nanoseconds(dds::steadyNs() - pending_since_ns_) >= kLockstepSetpointWait) {
        pending_ = false;  // the setpoint did not come: the law runs on what it has
        cycle(true);
        return;
      }
      if (core_.states() == seen) cycle(false);
    });
  }
  // Leaving (the gate is closed: no cycle runs any more): one last brake command.
  out_->write(core_.stopCommand());
}

}  // namespace hexapod::services
