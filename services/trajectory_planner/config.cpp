// trajectory_planner configuration: every field checked, errors name file, line and field.
#include "trajectory_planner.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "trajectory_planner.pb.h"

#include <cmath>
#include <stdexcept>

namespace hexapod::services {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

/// `v` if set (non-zero), else `fallback`; a set value must be finite and > 0.
double orDefault(double v, double fallback, const TextProtoLocations& w, const std::string& field) {
  w.check(std::isfinite(v) && v >= 0, field, "must be finite and >= 0 (0: the default)");
  return v == 0 ? fallback : v;
}

trajectory::Limits profile(const config::ProfileLimits& l, const std::string& name,
                           const TextProtoLocations& w) {
  w.check(positive(l.velocity()), name + ".velocity", "must be finite and > 0");
  w.check(positive(l.acceleration()), name + ".acceleration", "must be finite and > 0");
  w.check(positive(l.jerk()), name + ".jerk", "must be finite and > 0");
  return {l.velocity(), l.acceleration(), l.jerk()};
}

void within(const trajectory::Limits& l, const trajectory::Limits& hard, const std::string& name,
            const std::string& hard_name, const TextProtoLocations& w) {
  w.check(l.velocity <= hard.velocity, name + ".velocity", "exceeds " + hard_name + ".velocity");
  w.check(l.acceleration <= hard.acceleration, name + ".acceleration",
          "exceeds " + hard_name + ".acceleration");
  w.check(l.jerk <= hard.jerk, name + ".jerk", "exceeds " + hard_name + ".jerk");
}

}  // namespace

TrajectoryPlannerParams loadTrajectoryPlannerConfig(const dds::ServiceArgs& args,
                                                    dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::TrajectoryPlannerConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("trajectory_planner", args, m.common(), w);
  w.check(!m.geometry_file().empty(), "geometry_file", "missing");
  TrajectoryPlannerParams p;
  auto& c = p.planner;
  c.geometry = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  const auto& gws = c.geometry.workspace;

  p.rate_hz = orDefault(m.rate_hz(), 1000, w, "rate_hz");
  w.check(p.rate_hz >= 10 && p.rate_hz <= 10000, "rate_hz", "must be within 10..10000 Hz");
  p.status_rate_hz = orDefault(m.status_rate_hz(), 20, w, "status_rate_hz");
  w.check(p.status_rate_hz >= 0.1 && p.status_rate_hz <= 1000, "status_rate_hz",
          "must be within 0.1..1000 Hz");

  w.check(m.has_hard_translation(), "hard_translation",
          "missing (velocity, acceleration, jerk of the pivot)");
  w.check(m.has_hard_rotation(), "hard_rotation",
          "missing (velocity, acceleration, jerk of the rotation)");
  c.hard_limits.motion.translation = profile(m.hard_translation(), "hard_translation", w);
  c.hard_limits.motion.rotation = profile(m.hard_rotation(), "hard_rotation", w);
  const double hard_t = orDefault(m.hard_max_translation_m(), gws.translation_half_range.minCoeff(),
                                  w, "hard_max_translation_m");
  const double hard_r =
      orDefault(m.hard_max_rotation_rad(), gws.max_rotation, w, "hard_max_rotation_rad");
  w.check(hard_t <= gws.translation_half_range.minCoeff() + 1e-12, "hard_max_translation_m",
          "exceeds the geometry's workspace (" + c.geometry.source + ")");
  w.check(hard_r <= gws.max_rotation + 1e-12, "hard_max_rotation_rad",
          "exceeds the geometry's workspace (" + c.geometry.source + ")");
  c.hard_limits.workspace.translation_half_range = Eigen::Vector3d::Constant(hard_t);
  c.hard_limits.workspace.max_rotation = hard_r;

  w.check(m.has_translation(), "translation",
          "missing (initial velocity, acceleration, jerk of the pivot)");
  w.check(m.has_rotation(), "rotation",
          "missing (initial velocity, acceleration, jerk of the rotation)");
  c.initial_limits.motion.translation = profile(m.translation(), "translation", w);
  c.initial_limits.motion.rotation = profile(m.rotation(), "rotation", w);
  within(c.initial_limits.motion.translation, c.hard_limits.motion.translation, "translation",
         "hard_translation", w);
  within(c.initial_limits.motion.rotation, c.hard_limits.motion.rotation, "rotation",
         "hard_rotation", w);
  const double init_t = orDefault(m.max_translation_m(), hard_t, w, "max_translation_m");
  const double init_r = orDefault(m.max_rotation_rad(), hard_r, w, "max_rotation_rad");
  w.check(init_t <= hard_t, "max_translation_m", "exceeds hard_max_translation_m");
  w.check(init_r <= hard_r, "max_rotation_rad", "exceeds hard_max_rotation_rad");
  c.initial_limits.workspace.translation_half_range = Eigen::Vector3d::Constant(init_t);
  c.initial_limits.workspace.max_rotation = init_r;

  w.check(config::OnNewMove_IsValid(m.on_new_move()), "on_new_move", "unknown value");
  c.on_new_move = m.on_new_move() == config::ON_NEW_MOVE_REJECT ? tcs::OnNewMove::Reject
                                                                : tcs::OnNewMove::Blend;
  c.tracking.max_extrapolation =
      orDefault(m.tracking().max_extrapolation_s(), 0.1, w, "tracking.max_extrapolation_s");
  c.tracking.timeout = orDefault(m.tracking().timeout_s(), 0.5, w, "tracking.timeout_s");
  c.tracking.max_lead = orDefault(m.tracking().max_lead_s(), 60, w, "tracking.max_lead_s");
  w.check(c.tracking.max_extrapolation <= c.tracking.timeout, "tracking.max_extrapolation_s",
          "exceeds tracking.timeout_s");
  c.in_position_translation =
      orDefault(m.in_position_tolerance_m(), 1e-6, w, "in_position_tolerance_m");
  c.in_position_rotation =
      orDefault(m.in_position_tolerance_rad(), 1e-6, w, "in_position_tolerance_rad");
  c.settle_timeout = orDefault(m.settle_timeout_s(), 5, w, "settle_timeout_s");
  c.max_sensor_condition = orDefault(m.max_sensor_condition(), 100, w, "max_sensor_condition");
  w.check(c.max_sensor_condition >= 1, "max_sensor_condition", "must be >= 1");
  p.estimate_max_age = 1e-3 * orDefault(m.estimate_max_age_ms(), 100, w, "estimate_max_age_ms");
  c.estimate_timeout = orDefault(m.estimate_timeout_s(), 0.5, w, "estimate_timeout_s");
  c.lost_tracker_age = 1e-3 * orDefault(m.lost_tracker_age_ms(), 35, w, "lost_tracker_age_ms");
  w.check(c.lost_tracker_age < p.estimate_max_age, "lost_tracker_age_ms",
          "must be below estimate_max_age_ms");
  p.controller_timeout =
      1e-3 * orDefault(m.controller_timeout_ms(), 1000, w, "controller_timeout_ms");
  p.commanders.assign(m.commanders().begin(), m.commanders().end());
  if (p.commanders.empty()) p.commanders = {"tcs", "operator"};
  for (const auto& n : p.commanders)
    w.check(!n.empty() && n.find_first_of(",=/") == std::string::npos, "commanders",
            "\"" + n + "\": must be a certificate common name (no ',', '=' or '/')");
  p.telescope_timeout = orDefault(m.telescope_timeout_s(), 1.0, w, "telescope_timeout_s");
  if (m.has_compensation()) {
    const auto& mc = m.compensation();
    tcs::CompensationParams cp;
    cp.enabled = mc.enabled();
    cp.reference_temperature =
        orDefault(mc.reference_temperature_k(), 293.15, w, "compensation.reference_temperature_k");
    cp.catch_up_time = orDefault(mc.catch_up_time_s(), 2.0, w, "compensation.catch_up_time_s");
    const config::CompensationAxis* axes[6] = {&mc.x(),  &mc.y(),  &mc.z(),
                                               &mc.rx(), &mc.ry(), &mc.rz()};
    static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
    for (int a = 0; a < 6; ++a) {
      const auto& ax = *axes[a];
      const std::string f = std::string("compensation.") + names[a];
      w.check(ax.elevation_size() <= tcs::kCompensationTerms, f + ".elevation",
              "at most 5 terms (degree 4)");
      w.check(ax.temperature_size() <= tcs::kCompensationTerms - 1, f + ".temperature",
              "at most 4 terms (degree 4)");
      auto& out = cp.axes[static_cast<std::size_t>(a)];
      for (int i = 0; i < ax.elevation_size(); ++i) {
        w.check(std::isfinite(ax.elevation(i)), f + ".elevation", "not finite");
        out.elevation[static_cast<std::size_t>(i)] = ax.elevation(i);
      }
      for (int i = 0; i < ax.temperature_size(); ++i) {
        w.check(std::isfinite(ax.temperature(i)), f + ".temperature", "not finite");
        out.temperature[static_cast<std::size_t>(i) + 1] = ax.temperature(i);
      }
    }
    try {
      tcs::validate(cp);
    } catch (const std::invalid_argument& e) {
      w.fail("compensation", e.what());
    }
    c.compensation = cp;
  }
  try {
    tcs::Planner check(c);  // its own checks (and the path checker's) as a config error
  } catch (const std::invalid_argument& e) {
    w.fail("geometry_file", e.what());
  }
  return p;
}

}  // namespace hexapod::services
