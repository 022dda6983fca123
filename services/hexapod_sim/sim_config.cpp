// hexapod_sim's configuration file -> HexapodSimParams (the plant the simulator runs).
#include "sim_config.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod_sim.pb.h"

#include <cmath>

namespace hexapod::services {

HexapodSimParams loadHexapodSimConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::HexapodSimConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("hexapod_sim", args, m.common(), w);
  w.check(!m.geometry_file().empty(), "geometry_file", "missing");
  const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  HexapodSimParams p;
  auto& pp = p.plant;
  pp.actuators = g.actuators;
  pp.sensors = g.sensors.legs;
  pp.payload = g.payload;
  pp.initial_pose = g.home;
  w.check(m.elevation_rad() >= 0 && m.elevation_rad() <= M_PI / 2 + 1e-9, "elevation_rad",
          "must be within 0..pi/2");
  pp.elevation = m.elevation_rad();
  // The geometry's expansion coefficients: the parts grow once a TelescopeState gives
  // temperatures (at the reference temperature nothing changes).
  pp.thermal = g.thermal;
  auto& env = p.environment;
  env.follow_telescope = !m.telescope().ignore_telescope_state();
  const double slew = m.telescope().max_slew_rate_rad_per_s();
  w.check(std::isfinite(slew) && slew >= 0, "telescope.max_slew_rate_rad_per_s",
          "must be >= 0 (0: 0.2 rad/s)");
  if (slew > 0) env.max_slew_rate = slew;
  if (m.wind().enabled()) {
    w.check(g.wind.enabled(), "wind.enabled",
            "the geometry file has no `wind` spectrum (or every rms is 0)");
    env.wind = g.wind;
  }
  env.wind_seed = m.wind().seed() != 0 ? m.wind().seed() : 1;
  const auto& a = m.actuator();
  const double k = a.stiffness_n_per_m() > 0 ? a.stiffness_n_per_m() : g.actuator_axial_stiffness;
  w.check(k > 0, "actuator.stiffness_n_per_m", "missing here and in the geometry file");
  w.check(a.stiffness_scale() >= 0, "actuator.stiffness_scale", "must be > 0");
  pp.actuator.stiffness = k * (a.stiffness_scale() > 0 ? a.stiffness_scale() : 1.0);
  if (a.damping_n_s_per_m() > 0) pp.actuator.damping = a.damping_n_s_per_m();
  if (a.reflected_mass_kg() > 0) pp.actuator.reflected_mass = a.reflected_mass_kg();
  if (a.viscous_friction_n_s_per_m() > 0)
    pp.actuator.viscous_friction = a.viscous_friction_n_s_per_m();
  if (a.coulomb_friction_n() > 0) pp.actuator.coulomb_friction = a.coulomb_friction_n();
  if (a.force_limit_n() > 0) pp.actuator.force_limit = a.force_limit_n();
  if (a.servo_time_constant_s() > 0) pp.actuator.servo_time_constant = a.servo_time_constant_s();
  const auto& s = m.sensors();
  w.check(s.resolution_m() >= 0 && s.noise_sigma_m() >= 0 && s.systematic_half_range_m() >= 0,
          "sensors", "values must be >= 0");
  if (s.resolution_m() > 0) pp.sensor.resolution = s.resolution_m();
  pp.sensor.noise_sigma = s.noise_sigma_m();
  pp.sensor.systematic_half_range = s.systematic_half_range_m();
  if (s.seed() != 0) pp.sensor.seed = s.seed();
  env.probe_seed = pp.sensor.seed + 7;
  p.rate_hz = m.rate_hz() == 0 ? 1000 : m.rate_hz();
  w.check(p.rate_hz >= 10 && p.rate_hz <= 20000, "rate_hz", "must be within 10..20000 Hz");
  p.lockstep_resend_ms = m.lockstep_resend_ms() == 0 ? 50 : m.lockstep_resend_ms();
  w.check(p.lockstep_resend_ms >= 1, "lockstep_resend_ms", "must be >= 1 ms");
  p.lockstep_max_speed = m.lockstep_max_speed();
  w.check(p.lockstep_max_speed >= 0 && std::isfinite(p.lockstep_max_speed), "lockstep_max_speed",
          "must be >= 0 (0: unpaced)");
  p.drive_timeout_ms = m.drive_timeout_ms() == 0 ? 5 : m.drive_timeout_ms();
  // Every watchdog in the loop at most 5 ms (issue 13).
  w.check(p.drive_timeout_ms >= 1 && p.drive_timeout_ms <= 5, "drive_timeout_ms",
          "must be within 1..5 ms");
  try {
    plant::validate(pp);
  } catch (const std::invalid_argument& e) {
    w.fail("actuator", e.what());
  }
  return p;
}

HexapodSimParams loadHexapodSimParams(const std::string& config_file) {
  dds::ServiceArgs args;
  args.config_file = config_file;
  dds::ServiceContext ctx;
  return loadHexapodSimConfig(args, ctx);
}

}  // namespace hexapod::services
