// hexapod-bench precision: the first paper's claim on a telescope (issue 17), lockstep at
// 1 kHz in one process (plant -> sensors -> PoseEstimator -> law -> plant, as closed-loop):
//   slew          holding home through a 90 -> 20 deg elevation slew at 2 deg/s
//   thermal       actuators, structure, sensor mounts and bars 10 K colder over 10 minutes,
//                 sensor temperatures measured to the configured error (0.1 K)
//   wind          the configured wind wrench on the payload at 45 deg elevation
//   compensation  the planner's look-up compensation (tcs::Planner with
//                 PlannerConfig::compensation, commanded as the TCS would) through a slew,
//                 exposures and an off/on switch
//   crb           the estimator's measured pose covariance against the Cramer-Rao bound
// for the decoupled law, the conventional baseline (motor encoders) and the corrected
// conventional law (compliance correction with the nominal k 10 % off, zero calibrated under
// load), plus the decoupled law with 5 nm rms noise and one cycle of delay. The elevation
// reaches the laws as a 20 Hz TelescopeState-like stream through control::TelescopeFollower.
// Prints a table, a goals table and, as the last line, one JSON object (issue 17's keys).
// --plot DIR writes CSVs and PNGs (tools/hexapod-bench/precision_plot.py, /usr/bin/python3).
// Models and figures: docs/precision.md.
#include "bench.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod/control/conventional.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/estimator.hpp"
#include "hexapod/control/telescope_follower.hpp"
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/plant/wind.hpp"
#include "hexapod/tcs/compensation.hpp"
#include "hexapod/tcs/planner.hpp"
#include "hexapod/trajectory/user_frame.hpp"

#include "hexapod/cli/app.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::bench {

namespace {

constexpr double kDt = 1e-3;  // s, control period
constexpr double kDeg = M_PI / 180.0;
constexpr int kTelescopeDivider = 50;  // TelescopeState at 20 Hz

struct Options {
  std::string geometry;
  std::string plot_dir;
  bool short_profile = false;  // the ctest's: shorter slew, ramp and wind
  bool quiet = false;
  double stiffness_error = 0.1;  // corrected conventional: nominal k off by +-this
};

std::string findGeometry(const std::string& given) {
  if (!given.empty()) return given;
  const std::string found = findRepoFile("deploy/geometry/example.pbtxt");
  if (found.empty())
    throw std::runtime_error("precision: deploy/geometry/example.pbtxt not found (use --geometry)");
  return found;
}

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

/// Elevation (rad) of a slew from e0 to e1 starting at t0 at `rate` (rad/s) with `accel`
/// (rad/s^2) at both ends: trapezoidal velocity.
double slewAt(double t, double t0, double e0, double e1, double rate, double accel) {
  const double d = std::abs(e1 - e0), sgn = e1 > e0 ? 1.0 : -1.0;
  const double ta = rate / accel, da = 0.5 * accel * ta * ta;
  double tc = (d - 2 * da) / rate;
  double vmax = rate, tacc = ta;
  if (tc < 0) {  // triangular
    tacc = std::sqrt(d / accel);
    vmax = accel * tacc;
    tc = 0;
  }
  const double s = t - t0;
  double x;
  if (s <= 0)
    x = 0;
  else if (s < tacc)
    x = 0.5 * accel * s * s;
  else if (s < tacc + tc)
    x = 0.5 * accel * tacc * tacc + vmax * (s - tacc);
  else if (s < 2 * tacc + tc) {
    const double r = 2 * tacc + tc - s;
    x = d - 0.5 * accel * r * r;
  } else
    x = d;
  return e0 + sgn * x;
}
double slewDuration(double e0, double e1, double rate, double accel) {
  const double d = std::abs(e1 - e0), ta = rate / accel;
  if (d < rate * ta) return 2 * std::sqrt(d / accel);
  return 2 * ta + (d - rate * ta) / rate;
}

enum class Law { Decoupled, Conventional, CorrectedConventional };

struct Variant {
  Law law = Law::Decoupled;
  bool thermal_correction = true;  // decoupled: the estimator corrects bars and mounts
  double stiffness_scale = 1;      // corrected conventional: nominal k / true k
  double noise = 0;                // m, sensor white noise (1 sigma)
  int delay = 0;                   // cycles of transport delay
  std::string name;
};

/// What happens around the hexapod over one run (t from 0 at the start of the profile).
struct Profile {
  std::string name;
  double duration = 0;                        // s, measured
  double settle = 2.0;                        // s, before t = 0 (not measured)
  double measure_from = 0;                    // s, errors counted from here
  std::function<double(double)> elevation;    // rad
  std::function<double(double)> temperature;  // K offset from the reference (all parts)
  bool wind = false;
  bool compensation = false;
  /// The temperature probes carry their configured error (the thermal profile); elsewhere
  /// they are ideal, as the other sensors.
  bool probe_errors = false;
  std::function<bool(double)> exposing;
  std::function<int(double)> switch_at;   // compensation: +1 switch on, -1 off, 0 nothing
  std::function<bool(double)> demand_at;  // compensation: a new TCS demand this cycle
};

struct Sample {
  double t, elevation_deg, dtemp_k, pos_um, rot_urad;
  double applied_um[3], model_um[3];
  bool exposing;
};

struct Result {
  std::string profile, variant;
  double pos_max_um = 0, rot_max_urad = 0, pos_rms_um = 0, rot_rms_urad = 0;
  double pos_sum2 = 0, rot_sum2 = 0;
  long n = 0;
  Vector6d d_sum = Vector6d::Zero();
  double pos_fluct_rms_um = 0;  // rms of |d - mean d| (position): the part that moves
  bool faulted = false;
  std::string fault;
  // compensation figures
  double comp_error_um_max = 0;  // applied vs the model at the true elevation / temperature
  int exposure_steps = 0;        // cycles whose applied offset changed while exposing
  double switch_step_um = 0;     // setpoint change in the cycle of a switch
  double comp_tracking_um = 0;   // true pose vs demand + model (settled, not frozen)
  double max_setpoint_step_um = 0;
  std::vector<Sample> trace;  // 10 Hz
};

struct Bench {
  // The laws' gains (the tuning sweep sets them, tune()): decoupled inertia-weighted PID
  // (crossover, PI zeros, rad/s); conventional PID on motor-encoder lengths (kd N s/m, PI
  // zeros rad/s). Start: closed-loop's values.
  double dec_bandwidth = 100.0, dec_zero = 20.0;
  double conv_kd = 1e5, conv_zero = 4.0;
  HexapodGeometry g;
  trajectory::UserFrame frame;
  tcs::CompensationParams compensation;
  Options o;
};

/// The example look-up table: the elevation- and temperature-dependent corrections a
/// telescope's optical alignment would measure (polynomials; numbers of the order Rubin's
/// M2 hexapod applies: tens of um and arcsec over the elevation range). Data in
/// deploy/services/trajectory_planner.pbtxt's `compensation` when wired; here the bench's.
tcs::CompensationParams exampleCompensation(double reference_temperature) {
  tcs::CompensationParams c;
  c.reference_temperature = reference_temperature;
  c.catch_up_time = 2.0;
  // y (m): sag of the telescope's top end with elevation
  c.axes[1].elevation = {40e-6, -30e-6, 4e-6, 0, 0};
  // z (m): focus with elevation and with temperature
  c.axes[2].elevation = {-15e-6, 10e-6, 0, 0, 0};
  c.axes[2].temperature = {0, 3e-6, 0.05e-6, 0, 0};
  // rx (rad): tilt with elevation
  c.axes[3].elevation = {20e-6, -12e-6, 0, 0, 0};
  return c;
}

Result run(const Bench& b, const Profile& pr, const Variant& v, bool keep_trace = true) {
  const HexapodGeometry& g = b.g;
  const double Tref = g.thermal.reference_temperature;
  plant::PlantParams pp;
  pp.actuators = g.actuators;
  pp.sensors = g.sensors.legs;
  pp.payload = g.payload;
  pp.elevation = pr.elevation(-pr.settle);
  pp.actuator.stiffness = g.actuator_axial_stiffness;
  pp.initial_pose = g.home;
  pp.thermal = g.thermal;
  pp.substep = 1e-4;
  pp.sensor.noise_sigma = v.noise;
  pp.sensor.seed = 11;
  plant::Plant sim(pp);

  // Probes: one per bar plus one on the structure, each with a constant error within +-err.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double probe = pr.probe_errors ? g.thermal.temperature_error : 0.0;
  Vector6d bar_error;
  for (int n = 0; n < 6; ++n) bar_error(n) = probe * u(rng);
  const double structure_error = probe * u(rng);

  control::EstimatorParams ep;
  ep.sensors = g.sensors;
  ep.workspace = g.workspace;
  ep.sensor_noise = g.sensor_noise;
  ep.thermal = g.thermal;
  control::PoseEstimator estimator(ep);

  control::TelescopeFollowerParams fp;
  fp.initial_elevation = pp.elevation;
  control::TelescopeFollower follower(fp);

  control::DecoupledParams dp;
  dp.sensors = g.sensors.legs;
  dp.actuators = g.actuators;
  dp.payload = g.payload;
  dp.gravity = sim.gravity();
  dp.inertia_weighting = true;
  dp.pid = control::pidFromBandwidth(b.dec_bandwidth, b.dec_zero, 10.0);
  dp.force_limit.setConstant(pp.actuator.force_limit);
  dp.max_following_error = 2e-3;
  dp.sensor_timeout = dp.setpoint_timeout = (v.delay + 2) * kDt;
  control::DecoupledController dec(dp);

  control::ConventionalParams cp;
  cp.actuators = g.actuators;
  cp.payload = g.payload;
  cp.gravity = sim.gravity();
  cp.pid = control::pidFromBandwidth(b.conv_kd, b.conv_zero, 2e4);
  cp.force_limit.setConstant(pp.actuator.force_limit);
  cp.max_following_error = 2e-3;
  // Zero calibrated under load: at home, at the zenith, at the reference temperature, the
  // encoders are zeroed so that they read the IK lengths; the correction then adds the
  // change of the modelled load over the nominal k.
  Vector6d encoder_offset = Vector6d::Zero();
  if (v.law == Law::CorrectedConventional) {
    const Vector6d f_cal =
        legForcesHoldingPayload(g.actuators, g.home, g.payload, gravityAtElevation(M_PI / 2));
    encoder_offset = -f_cal / pp.actuator.stiffness;  // measured at the calibration: exact
    cp.compliance.enabled = true;
    cp.compliance.nominal_stiffness = pp.actuator.stiffness * v.stiffness_scale;
    cp.compliance.zero_load = f_cal;
  }
  control::ConventionalController conv(cp);

  std::unique_ptr<plant::WindGenerator> wind;
  if (pr.wind && g.wind.enabled()) wind = std::make_unique<plant::WindGenerator>(g.wind, 5);
  // The compensation profile runs the planner (the TCS's demands, in lockstep) with the
  // look-up table; `model` evaluates the same table independently.
  std::unique_ptr<tcs::Planner> planner;
  std::unique_ptr<tcs::Compensation> model_of;
  if (pr.compensation) {
    tcs::PlannerConfig pc;
    pc.geometry = g;
    pc.hard_limits.motion.translation = {0.02, 0.05, 0.5};
    pc.hard_limits.motion.rotation = {5e-3, 1.25e-2, 0.125};
    pc.hard_limits.workspace.translation_half_range = g.workspace.translation_half_range;
    pc.hard_limits.workspace.max_rotation = g.workspace.max_rotation;
    pc.initial_limits = pc.hard_limits;
    pc.compensation = b.compensation;
    planner = std::make_unique<tcs::Planner>(pc);
    model_of = std::make_unique<tcs::Compensation>(b.compensation);
  }
  std::uint64_t next_command = 1;
  auto send = [&](tcs::CommandKind k, double now) {
    tcs::Command c;
    c.id = next_command++;
    c.sender = "hexapod-bench precision";
    c.kind = k;
    planner->command(c, now);
    for (const tcs::Ack& a : planner->takeAcks())
      if (a.result == tcs::AckResult::Rejected || a.result == tcs::AckResult::Failed)
        fmt::print(stderr, "precision: planner refused {} at {:.3f} s: {}\n", tcs::toString(k), now,
                   a.reason);
    planner->takeEvents();
  };
  std::optional<Pose> last_estimate;

  Result r;
  r.profile = pr.name;
  r.variant = v.name;
  const trajectory::UserPose demand;  // hold home (user frame origin)
  std::deque<control::ActuatorCommand> pipe(static_cast<std::size_t>(v.delay),
                                            control::ActuatorCommand{});
  for (auto& c : pipe) c.force = sim.holdingForces(g.home);
  bool enabled = false;
  Pose target = g.home, last_target = g.home;
  long step = 0;
  const long n_steps = std::lround((pr.settle + pr.duration) / kDt);
  for (long i = 0; i < n_steps; ++i, ++step) {
    const double t = -pr.settle + static_cast<double>(i) * kDt;
    // The telescope and the environment at t.
    const double el = pr.elevation(t);
    const double dT = pr.temperature ? pr.temperature(t) : 0.0;
    sim.setElevation(el);
    sim.setTemperatures(Temperatures::uniform(Tref + dT));
    if (wind) sim.setDisturbance(smoothstep((t + pr.settle) / 2.0) * wind->wrench(t));
    const bool exposing = pr.exposing ? pr.exposing(t) : false;
    if (step % kTelescopeDivider == 0) {
      follower.onSample(el, t);
      if (v.thermal_correction)
        estimator.setTemperatures(Vector6d::Constant(Tref + dT) + bar_error,
                                  Tref + dT + structure_error);
    }
    const double el_used = follower.update(t);
    dec.setGravity(follower.gravity());
    conv.setGravity(follower.gravity());

    // The demand (plus the compensation, through the planner).
    trajectory::UserPose up = demand;
    Vector6d applied = Vector6d::Zero(), model = Vector6d::Zero();
    bool comp_settled = false;
    const double temp_meas = Tref + dT + structure_error;
    if (planner) {
      if (pr.switch_at) {
        const int s = pr.switch_at(t);
        if (s != 0) planner->setCompensationEnabled(s > 0);
      }
      const double pt = t + pr.settle;  // the planner's clock starts at 0
      if (i == 2) send(tcs::CommandKind::Enable, pt);
      if (i == 3) send(tcs::CommandKind::Home, pt);  // the demand: home, compensated
      if (pr.demand_at && pr.demand_at(t)) send(tcs::CommandKind::Home, pt);
      tcs::PlannerInputs pin;
      pin.time = pt;
      pin.estimate = last_estimate;
      pin.telescope = tcs::TelescopeInput{el_used, temp_meas, exposing};
      const tcs::SetpointOut so = planner->step(pin);
      planner->takeAcks();
      planner->takeEvents();
      const tcs::Status st = planner->status();
      applied = st.compensation;
      comp_settled = !st.compensation_frozen && !st.compensation_catching_up;
      // The model at what the TelescopeState says now (the true elevation, the probe's
      // temperature): the applied offset must equal it once settled.
      model = st.compensation_enabled ? model_of->model(el, temp_meas) : Vector6d::Zero();
      target = so.sample.pose;
    } else {
      target = b.frame.toBase(up);
    }

    const plant::SensorReading reading = sim.readSensors();
    std::array<int, 6> status{};
    for (int n = 0; n < 6; ++n) status[static_cast<std::size_t>(n)] = reading.status[n];
    const control::PoseEstimate& est = estimator.estimate(reading.lengths, status);
    if (est.valid)
      last_estimate = est.pose;
    else
      last_estimate.reset();

    control::ActuatorCommand cmd;
    if (v.law == Law::Decoupled) {
      control::DecoupledInput in;
      in.now = in.sensor_time = in.setpoint_time = t;
      // The law closes on the lengths FK used (thermally corrected when temperatures are in).
      in.measured_lengths = reading.allOk() ? estimator.correctedLengths() : reading.lengths;
      in.sensors_ok = reading.allOk();
      in.pose = est.pose;
      in.pose_valid = est.valid;
      in.desired_lengths = legLengths(g.sensors.legs, target);
      if (!enabled) enabled = dec.enable();
      cmd = dec.update(in);
      if (dec.state() == control::ControllerState::Fault && !r.faulted) {
        r.faulted = true;
        r.fault = control::toString(dec.fault());
      }
    } else {
      control::ConventionalInput in;
      in.now = in.sample_time = in.setpoint_time = t;
      in.motor_lengths = sim.motorPositions() + encoder_offset;
      in.encoders_ok = true;
      in.desired_pose = target;
      if (!enabled) enabled = conv.enable();
      cmd = conv.update(in);
      if (conv.state() == control::ControllerState::Fault && !r.faulted) {
        r.faulted = true;
        r.fault = control::toString(conv.fault());
      }
    }
    pipe.push_back(cmd);
    const control::ActuatorCommand applied_cmd = pipe.front();
    pipe.pop_front();
    sim.setBrake(applied_cmd.mode == control::ActuatorMode::Brake);
    sim.step(applied_cmd.force, kDt);

    if (t < pr.measure_from) {
      last_target = target;
      continue;
    }
    // Errors of the true pose against the demand (plus the model's compensation).
    trajectory::UserPose want = demand;
    want.translation += model.head<3>();
    want.rotation += model.tail<3>();
    const Pose wanted = planner ? b.frame.toBase(want) : target;
    const Vector6d d = difference(sim.truePose(), wanted);
    const double pos = 1e6 * d.head<3>().norm(), rot = 1e6 * d.tail<3>().norm();
    r.pos_max_um = std::max(r.pos_max_um, pos);
    r.rot_max_urad = std::max(r.rot_max_urad, rot);
    r.pos_sum2 += pos * pos;
    r.d_sum += 1e6 * d;
    r.rot_sum2 += rot * rot;
    ++r.n;
    if (planner) {
      const double step_um = 1e6 * (target.position - last_target.position).norm();
      r.max_setpoint_step_um = std::max(r.max_setpoint_step_um, step_um);
      if (pr.switch_at && pr.switch_at(t) != 0)
        r.switch_step_um = std::max(r.switch_step_um, step_um);
      if (exposing && !(target.position == last_target.position &&
                        target.rotation.coeffs() == last_target.rotation.coeffs()))
        ++r.exposure_steps;
      if (comp_settled) {
        r.comp_error_um_max =
            std::max(r.comp_error_um_max, 1e6 * (applied - model).head<3>().norm());
        r.comp_tracking_um = std::max(r.comp_tracking_um, pos);
      }
    }
    last_target = target;
    if (keep_trace && step % 100 == 0) {
      Sample s{t, el / kDeg, dT, pos, rot, {0, 0, 0}, {0, 0, 0}, exposing};
      for (int k = 0; k < 3; ++k) {
        s.applied_um[k] = 1e6 * applied(k);
        s.model_um[k] = 1e6 * model(k);
      }
      r.trace.push_back(s);
    }
  }
  if (r.n > 0) {
    r.pos_rms_um = std::sqrt(r.pos_sum2 / static_cast<double>(r.n));
    r.rot_rms_urad = std::sqrt(r.rot_sum2 / static_cast<double>(r.n));
    const double m2 = (r.d_sum.head<3>() / static_cast<double>(r.n)).squaredNorm();
    r.pos_fluct_rms_um = std::sqrt(std::max(0.0, r.pos_sum2 / static_cast<double>(r.n) - m2));
  }
  return r;
}

// --- Profiles -------------------------------------------------------------------------------

Profile slewProfile(bool short_profile) {
  Profile p;
  p.name = "slew";
  const double e0 = 90 * kDeg, e1 = short_profile ? 70 * kDeg : 20 * kDeg;
  const double rate = 2 * kDeg, accel = 1 * kDeg;  // 2 deg/s, 1 deg/s^2
  const double t0 = 1.0;
  p.duration = t0 + slewDuration(e0, e1, rate, accel) + 3.0;
  p.elevation = [=](double t) { return slewAt(t, t0, e0, e1, rate, accel); };
  return p;
}

Profile thermalProfile(bool short_profile) {
  Profile p;
  p.name = "thermal";
  const double ramp = short_profile ? 30.0 : 600.0;  // 10 K colder over 10 minutes
  p.duration = ramp + (short_profile ? 2.0 : 10.0);
  p.elevation = [](double) { return 60 * kDeg; };
  p.temperature = [=](double t) { return -10.0 * smoothstep(t / ramp); };
  p.probe_errors = true;
  return p;
}

Profile windProfile(bool short_profile) {
  Profile p;
  p.name = "wind";
  p.duration = short_profile ? 20.0 : 120.0;
  p.settle = 5.0;  // the wind ramps in over the first 2 s of the settle
  p.elevation = [](double) { return 45 * kDeg; };
  p.wind = true;
  return p;
}

/// Slew 90 -> 20 deg, then tracking slowly (0.004 deg/s) through a 30 s exposure, catch-up,
/// a switch off (held until the next demand), a demand, a switch on, a demand, a second slew
/// to 50 deg; the structure cools by 2 K over the run (the temperature terms).
Profile compensationProfile(bool short_profile) {
  Profile p;
  p.name = "compensation";
  p.settle = 3.0;  // enable, then the first demand (home) settles before t = 0
  const double rate = 2 * kDeg, accel = 1 * kDeg;
  const double e1 = short_profile ? 70 * kDeg : 20 * kDeg,
               e2 = short_profile ? 80 * kDeg : 50 * kDeg;
  const double t1 = 1.0 + slewDuration(90 * kDeg, e1, rate, accel) + 1.0;  // exposure start
  const double exp_len = short_profile ? 5.0 : 30.0;
  const double t_off = t1 + exp_len + 4.0, t_dem1 = t_off + 2.0, t_on = t_dem1 + 4.0,
               t_dem2 = t_on + 2.0, t_slew2 = t_dem2 + 4.0;
  p.duration = t_slew2 + slewDuration(e1, e2, rate, accel) + 4.0;
  const double track = 0.004 * kDeg;
  p.elevation = [=](double t) {
    if (t < t1) return slewAt(t, 1.0, 90 * kDeg, e1, rate, accel);
    if (t < t_slew2) return e1 + track * (t - t1);
    return slewAt(t, t_slew2, e1 + track * (t_slew2 - t1), e2, rate, accel);
  };
  const double total = p.duration;
  p.temperature = [=](double t) { return -2.0 * std::clamp(t / total, 0.0, 1.0); };
  p.compensation = true;
  p.exposing = [=](double t) { return t >= t1 && t < t1 + exp_len; };
  p.switch_at = [=](double t) {
    if (std::abs(t - t_off) < kDt / 2) return -1;
    if (std::abs(t - t_on) < kDt / 2) return 1;
    return 0;
  };
  p.demand_at = [=](double t) {
    return std::abs(t - t_dem1) < kDt / 2 || std::abs(t - t_dem2) < kDt / 2;
  };
  return p;
}

// --- Cramer-Rao bound -----------------------------------------------------------------------

struct CrbPoint {
  Pose pose;
  Vector6d bound_sd, measured_sd;
  double ratio_max = 0;
};

/// Poses over the workspace: the box's 27 grid points (corners, edges, faces, centre) at
/// R = I, and the largest rotation about each axis (both signs) at the centre.
std::vector<Pose> workspacePoses(const HexapodGeometry& g, bool short_profile) {
  std::vector<Pose> out;
  const Eigen::Vector3d h = g.workspace.translation_half_range;
  const std::vector<double> steps =
      short_profile ? std::vector<double>{-1.0, 1.0} : std::vector<double>{-1.0, 0.0, 1.0};
  for (double x : steps)
    for (double y : steps)
      for (double z : steps) {
        Pose p = g.home;
        p.position += Eigen::Vector3d(x * h.x(), y * h.y(), z * h.z());
        out.push_back(p);
      }
  for (int a = 0; a < 3; ++a)
    for (double s : {-1.0, 1.0}) {
      Pose p = g.home;
      p.rotation = Eigen::Quaterniond(
                       Eigen::AngleAxisd(s * g.workspace.max_rotation, Eigen::Vector3d::Unit(a))) *
                   g.home.rotation;
      out.push_back(p);
    }
  return out;
}

std::vector<CrbPoint> crb(const Bench& b, int samples) {
  const HexapodGeometry& g = b.g;
  std::vector<CrbPoint> out;
  plant::PlantParams pp;
  pp.actuators = g.actuators;
  pp.sensors = g.sensors.legs;
  pp.payload = g.payload;
  pp.actuator.stiffness = g.actuator_axial_stiffness;
  pp.initial_pose = g.home;
  pp.sensor.noise_sigma = g.sensor_noise;
  pp.sensor.seed = 3;
  plant::Plant sim(pp);
  control::EstimatorParams ep;
  ep.sensors = g.sensors;
  ep.workspace = g.workspace;
  ep.max_condition = 1e3;
  for (const Pose& pose : workspacePoses(g, b.o.short_profile)) {
    CrbPoint c;
    c.pose = pose;
    const Matrix6d bound = poseCovarianceBound(g.sensors.legs, pose, g.sensor_noise);
    c.bound_sd = bound.diagonal().cwiseSqrt();
    sim.reset(pose);
    control::PoseEstimator est(ep);
    Vector6d sum = Vector6d::Zero();
    Matrix6d sum2 = Matrix6d::Zero();
    int n = 0;
    for (int k = 0; k < samples; ++k) {
      const plant::SensorReading rd = sim.readSensors();
      const control::PoseEstimate& e = est.estimate(rd.lengths, std::array<int, 6>{});
      if (!e.valid) continue;
      const Vector6d d = difference(e.pose, pose);
      sum += d;
      sum2 += d * d.transpose();
      ++n;
    }
    if (n < 2) throw std::runtime_error("precision crb: the estimator gave no valid pose");
    const Vector6d mean = sum / n;
    const Matrix6d cov = (sum2 - n * mean * mean.transpose()) / (n - 1);
    c.measured_sd = cov.diagonal().cwiseSqrt();
    c.ratio_max = c.measured_sd.cwiseQuotient(c.bound_sd).maxCoeff();
    out.push_back(c);
  }
  return out;
}

// --- Output ---------------------------------------------------------------------------------

void writeTraces(const std::string& dir, const std::vector<const Result*>& rs) {
  std::ofstream f(dir + "/precision_traces.csv");
  f << "profile,variant,t_s,elevation_deg,dtemp_k,pos_err_um,rot_err_urad,applied_x_um,"
       "applied_y_um,applied_z_um,model_x_um,model_y_um,model_z_um,exposing\n";
  for (const Result* r : rs)
    for (const Sample& s : r->trace)
      f << fmt::format(
          "{},{},{:.3f},{:.5f},{:.5f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
          "{:.6g},{}\n",
          r->profile, r->variant, s.t, s.elevation_deg, s.dtemp_k, s.pos_um, s.rot_urad,
          s.applied_um[0], s.applied_um[1], s.applied_um[2], s.model_um[0], s.model_um[1],
          s.model_um[2], s.exposing ? 1 : 0);
  if (!f) throw std::runtime_error("precision: cannot write " + dir + "/precision_traces.csv");
}

void writeCrb(const std::string& dir, const std::vector<CrbPoint>& c) {
  std::ofstream f(dir + "/precision_crb.csv");
  f << "pose,x_mm,y_mm,z_mm,rot_mrad,bound_x_nm,bound_y_nm,bound_z_nm,bound_rx_nrad,bound_ry_nrad,"
       "bound_rz_nrad,meas_x_nm,meas_y_nm,meas_z_nm,meas_rx_nrad,meas_ry_nrad,meas_rz_nrad,"
       "ratio_max\n";
  int i = 0;
  for (const CrbPoint& p : c) {
    const Eigen::AngleAxisd aa(p.pose.rotation);
    f << fmt::format("{},{:.1f},{:.1f},{:.1f},{:.3f}", i++, 1e3 * p.pose.position.x(),
                     1e3 * p.pose.position.y(), 1e3 * p.pose.position.z(), 1e3 * aa.angle());
    for (int k = 0; k < 6; ++k) f << fmt::format(",{:.4f}", 1e9 * p.bound_sd(k));
    for (int k = 0; k < 6; ++k) f << fmt::format(",{:.4f}", 1e9 * p.measured_sd(k));
    f << fmt::format(",{:.4f}\n", p.ratio_max);
  }
}

std::string plotScript() {
  const std::string rel = "tools/hexapod-bench/precision_plot.py";
  const std::filesystem::path in_source = std::filesystem::path(HEXAPOD_SOURCE_DIR) / rel;
  if (std::filesystem::exists(in_source)) return in_source.lexically_normal().string();
  return findRepoFile(rel);
}

// --- Tuning: the same sweep for both laws -----------------------------------------------
// Each law gets the same grid (0.5-2 x its starting gain x PI zeros 4-40 rad/s) on the wind
// profile at 45 deg; a point counts only if neither it nor the same point with one more cycle
// of delay faults and the two rms are within a factor 2 (a delay margin: a loop near its
// limit changes a lot with one cycle); the lower worse-of-the-two rms wins.
struct TunePoint {
  double gain, zero, rms_um, rms_delayed_um;
  bool ok;
};

std::vector<TunePoint> tune(Bench& b, Law law, bool short_profile) {
  Profile p;
  p.name = "tune";
  p.duration = short_profile ? 3.0 : 10.0;
  p.settle = short_profile ? 2.0 : 3.0;
  p.elevation = [](double) { return 45 * kDeg; };
  p.wind = true;
  // 0.5, 1, 1.5 and 2 x each law's starting gain (--short: 1 and 2 x; zeros 10-40).
  const double start = law == Law::Decoupled ? 100.0 : 1e5;
  const std::vector<double> scales =
      short_profile ? std::vector<double>{1, 2} : std::vector<double>{0.5, 1, 1.5, 2};
  const std::vector<double> zeros =
      short_profile ? std::vector<double>{10, 20, 40} : std::vector<double>{4, 10, 20, 40};
  std::vector<double> gains;
  for (double sc : scales) gains.push_back(sc * start);
  std::vector<TunePoint> out;
  const TunePoint* best = nullptr;
  for (double gn : gains)
    for (double z : zeros) {
      if (law == Law::Decoupled && z >= 0.5 * gn) continue;
      Bench t = b;
      (law == Law::Decoupled ? t.dec_bandwidth : t.conv_kd) = gn;
      (law == Law::Decoupled ? t.dec_zero : t.conv_zero) = z;
      const Variant v0{law, true, 1, 0, 0, "tune"}, v1{law, true, 1, 0, 1, "tune"};
      const Result r0 = run(t, p, v0, false), r1 = run(t, p, v1, false);
      const double a = r0.pos_fluct_rms_um, c = r1.pos_fluct_rms_um;
      const bool ok = !r0.faulted && !r1.faulted && std::isfinite(a) && std::isfinite(c) &&
                      std::max(a, c) <= 2 * std::min(a, c);
      out.push_back({gn, z, a, c, ok});
    }
  // Score: the worse of the two runs.
  auto score = [](const TunePoint& q) { return std::max(q.rms_um, q.rms_delayed_um); };
  for (const TunePoint& q : out)
    if (q.ok && (!best || score(q) < score(*best))) best = &q;
  if (best) {
    (law == Law::Decoupled ? b.dec_bandwidth : b.conv_kd) = best->gain;
    (law == Law::Decoupled ? b.dec_zero : b.conv_zero) = best->zero;
  }
  return out;
}

/// Pose displacement (um, origin) that leg-length errors dl of the actuators cause at `pose`.
double actuatorErrorUm(const HexapodGeometry& g, const Pose& pose, const Vector6d& dl) {
  const Matrix6d J = lengthJacobian(g.actuators, pose);
  return 1e6 * J.partialPivLu().solve(dl).head<3>().norm();
}

void addOptions(CLI::App& sub, Options& o) {
  sub.add_option("--geometry", o.geometry, "Geometry file; default: deploy/geometry/example.pbtxt")
      ->type_name("FILE");
  sub.add_option("--plot", o.plot_dir,
                 "Write precision_traces.csv, precision_crb.csv and PNG figures into DIR "
                 "(/usr/bin/python3 with matplotlib)")
      ->type_name("DIR");
  sub.add_flag("--short", o.short_profile,
               "Short profiles (slew 90->70 deg, 30 s thermal ramp, 20 s wind): the ctest's");
  sub.add_option("--stiffness-error", o.stiffness_error,
                 "Corrected conventional: the nominal k is off by +- this fraction")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  sub.add_flag("--quiet", o.quiet, "Only the JSON line");
}

struct Goal {
  std::string what;
  double value, limit;
  bool at_most;  // value <= limit (else value >= limit)
  bool ok() const { return at_most ? value <= limit : value >= limit; }
};

int runPrecision(const Options& o) {
  Bench b;
  b.o = o;
  b.g = loadGeometry(findGeometry(o.geometry));
  b.frame = trajectory::UserFrame(b.g.home, b.g.pivot);
  b.compensation = exampleCompensation(b.g.thermal.reference_temperature);
  const HexapodGeometry& g = b.g;

  if (!o.quiet)
    fmt::print("hexapod-bench precision: {} ({} kg), lockstep 1 kHz, TelescopeState 20 Hz{}\n",
               g.source, g.payload.mass, o.short_profile ? ", SHORT profiles" : "");
  const std::vector<TunePoint> tune_dec = tune(b, Law::Decoupled, o.short_profile);
  const std::vector<TunePoint> tune_conv = tune(b, Law::Conventional, o.short_profile);
  if (!o.quiet) {
    fmt::print(
        "  tuning (the same sweep for both: wind at 45 deg, {} s; ok = no fault and one "
        "more cycle of delay changes the rms by at most 2x):\n",
        o.short_profile ? 3 : 10);
    for (const auto* set : {&tune_dec, &tune_conv}) {
      const bool d = set == &tune_dec;
      for (const TunePoint& q : *set)
        fmt::print(
            "    {:<13} {} {:>8.3g} {}  zeros {:>4} rad/s  wind rms {:>10.5f} um  "
            "+1 cycle {:>10.5f} um  {}\n",
            d ? "decoupled" : "conventional", d ? "crossover" : "kd", q.gain, d ? "rad/s" : "N s/m",
            q.zero, q.rms_um, q.rms_delayed_um, q.ok ? "ok" : "rejected");
    }
  }
  const Variant dec{Law::Decoupled, true, 1, 0, 0, "decoupled"};
  const Variant dec_unc{Law::Decoupled, false, 1, 0, 0, "decoupled_uncorrected"};
  const Variant conv{Law::Conventional, true, 1, 0, 0, "conventional"};
  const Variant cc_lo{Law::CorrectedConventional, true, 1 - o.stiffness_error, 0, 0,
                      "corrected_conventional_k-"};
  const Variant cc_hi{Law::CorrectedConventional, true, 1 + o.stiffness_error, 0, 0,
                      "corrected_conventional_k+"};
  const Variant noisy{Law::Decoupled, true, 1, 5e-9, 1, "decoupled_noise_delay"};

  std::vector<std::unique_ptr<Result>> all;
  auto go = [&](const Profile& p, const Variant& v) -> const Result& {
    all.push_back(std::make_unique<Result>(run(b, p, v)));
    return *all.back();
  };
  const Profile slew = slewProfile(o.short_profile), thermal = thermalProfile(o.short_profile),
                wind = windProfile(o.short_profile), compp = compensationProfile(o.short_profile);
  const Result& s_dec = go(slew, dec);
  const Result& s_conv = go(slew, conv);
  const Result& s_cl = go(slew, cc_lo);
  const Result& s_ch = go(slew, cc_hi);
  const Result& s_noisy = go(slew, noisy);
  const Result& t_dec = go(thermal, dec);
  const Result& t_unc = go(thermal, dec_unc);
  const Result& t_conv = go(thermal, conv);
  const Result& t_cl = go(thermal, cc_lo);
  const Result& t_ch = go(thermal, cc_hi);
  const Result& t_noisy = go(thermal, noisy);
  const Result& w_dec = go(wind, dec);
  const Result& w_conv = go(wind, conv);
  const Result& w_cl = go(wind, cc_lo);
  const Result& w_ch = go(wind, cc_hi);
  const Result& w_noisy = go(wind, noisy);
  const Result& c_dec = go(compp, dec);
  const std::vector<CrbPoint> crbs = crb(b, o.short_profile ? 3000 : 5000);
  double crb_ratio = 0;
  for (const CrbPoint& c : crbs) crb_ratio = std::max(crb_ratio, c.ratio_max);

  // The models' own figures, for the goals.
  double deflection_um = 0;  // the plain baseline's: the static F/k over the slew
  for (double e = 90; e >= (o.short_profile ? 70.0 : 20.0) - 1e-9; e -= 1) {
    const Vector6d f =
        legForcesHoldingPayload(g.actuators, g.home, g.payload, gravityAtElevation(e * kDeg));
    deflection_um =
        std::max(deflection_um, actuatorErrorUm(g, g.home, -f / g.actuator_axial_stiffness));
  }
  const double dT_end = thermal.temperature(thermal.duration);
  Vector6d growth = g.thermal.actuator_expansion * legLengths(g.actuators, g.home) * -dT_end;
  const double growth_um = actuatorErrorUm(g, g.home, growth);
  const double bar_len = legLengths(g.sensors.legs, g.home).maxCoeff();
  const double bar_growth_um =
      1e6 * g.thermal.sensor_bar_expansion * bar_len * std::max(g.thermal.temperature_error, 1e-3);
  // The same probe errors carried to the pose: worst case over their signs of the position
  // error J_s^-1 dl, dl_n = alpha_bar L_n dT_n (each bar) + the mounts' term (one probe).
  double bar_limit_um = 0;
  {
    const double err = std::max(g.thermal.temperature_error, 1e-3);
    const Vector6d L = legLengths(g.sensors.legs, g.home);
    const Matrix6d Ji = lengthJacobian(g.sensors.legs, g.home).inverse();
    Vector6d mount;  // dl per kelvin of the mounts
    {
      Vector6d l = L;
      ThermalModel m = g.thermal;
      m.sensor_bar_expansion = 0;
      correctSensorLengths(m, g.sensors.legs, g.home, Vector6d::Zero(),
                           m.reference_temperature + 1.0, l);
      mount = L - l;
    }
    for (int mask = 0; mask < 128; ++mask) {
      Vector6d dl;
      for (int n = 0; n < 6; ++n)
        dl(n) = ((mask >> n) & 1 ? 1.0 : -1.0) * g.thermal.sensor_bar_expansion * L(n) * err;
      dl += ((mask >> 6) & 1 ? 1.0 : -1.0) * err * mount;
      bar_limit_um = std::max(bar_limit_um, 1e6 * (Ji * dl).head<3>().norm());
    }
  }

  const double cc_slew = std::max(s_cl.pos_max_um, s_ch.pos_max_um);
  const double cc_thermal = std::max(t_cl.pos_max_um, t_ch.pos_max_um);
  const double cc_wind = std::max(w_cl.pos_fluct_rms_um, w_ch.pos_fluct_rms_um);

  if (!o.quiet) {
    fmt::print(
        "  laws as tuned: decoupled PID bandwidth {} rad/s zeros {} rad/s; conventional kd {:.3g} "
        "N s/m zeros {} rad/s; corrected conventional: k_nominal = (1 +- {}) k\n",
        b.dec_bandwidth, b.dec_zero, b.conv_kd, b.conv_zero, o.stiffness_error);
    fmt::print("\n  {:<13} {:<28} {:>11} {:>12} {:>11} {:>12} {:>10}  {}\n", "profile", "variant",
               "pos max um", "rot max urad", "pos rms um", "rot rms urad", "moving um", "state");
    for (const auto& r : all)
      fmt::print("  {:<13} {:<28} {:>11.4f} {:>12.4f} {:>11.5f} {:>12.5f} {:>10.5f}  {}\n",
                 r->profile, r->variant, r->pos_max_um, r->rot_max_urad, r->pos_rms_um,
                 r->rot_rms_urad, r->pos_fluct_rms_um, r->faulted ? r->fault : "ok");
    fmt::print(
        "\n  compensation: applied vs model max {:.6f} um (settled, not frozen), "
        "{} changes while exposing, setpoint step at a switch {:.6f} um, largest setpoint "
        "step {:.4f} um/ms, platform vs demand+model {:.4f} um\n",
        c_dec.comp_error_um_max, c_dec.exposure_steps, c_dec.switch_step_um,
        c_dec.max_setpoint_step_um, c_dec.comp_tracking_um);
    fmt::print(
        "  estimator vs Cramer-Rao bound ({} poses over the workspace, sigma {} nm): "
        "worst axis ratio {:.4f}\n",
        crbs.size(), 1e9 * g.sensor_noise, crb_ratio);
    fmt::print(
        "  models: static deflection over the slew {:.3f} um; actuator growth at {} K "
        "{:.3f} um; bar growth over the probe error {:.4f} um (one bar), {:.4f} um (all probes' "
        "worst case, at the pose)\n",
        deflection_um, dT_end, growth_um, bar_growth_um, bar_limit_um);
  }
  const std::vector<Goal> goals = {
      {"decoupled slew um <= 0.1", s_dec.pos_max_um, 0.1, true},
      {"decoupled slew urad <= 0.1", s_dec.rot_max_urad, 0.1, true},
      {"decoupled thermal um <= probe-error bound (bars+mounts)", t_dec.pos_max_um, bar_limit_um,
       true},
      {"conventional slew um >= modelled deflection", s_conv.pos_max_um, 0.95 * deflection_um,
       false},
      {"conventional thermal um >= actuator growth", t_conv.pos_max_um, 0.95 * growth_um, false},
      {"decoupled slew x10 below corrected conventional", 10 * s_dec.pos_max_um, cc_slew, true},
      {"decoupled thermal x10 below corrected conventional", 10 * t_dec.pos_max_um, cc_thermal,
       true},
      {"noisy (5 nm, 1 cycle) pose error um <= 0.01", s_noisy.pos_rms_um, 0.01, true},
      {"wind rms x10 below conventional", 10 * w_dec.pos_fluct_rms_um, w_conv.pos_fluct_rms_um,
       true},
      {"compensation error um <= 0.01", c_dec.comp_error_um_max, 0.01, true},
      {"exposure compensation steps == 0", static_cast<double>(c_dec.exposure_steps), 0, true},
      {"estimator / CRB <= 1.1", crb_ratio, 1.1, true},
  };
  bool all_ok = true;
  for (const Goal& q : goals) all_ok = all_ok && q.ok();
  for (const auto& r : all)
    if (r->faulted && r->variant.rfind("decoupled", 0) == 0) all_ok = false;
  if (!o.quiet) {
    fmt::print("\n  goals (issue 17):\n");
    for (const Goal& q : goals)
      fmt::print("    {:<4} {:<52} {:>12.5g} {} {:.5g}\n", q.ok() ? "ok" : "FAIL", q.what, q.value,
                 q.at_most ? "<=" : ">=", q.limit);
    fmt::print(
        "  noisy figures beside the ideal ones: slew max {:.4f} um rms {:.5f} um; thermal "
        "max {:.4f} um; wind rms {:.5f} um; corrected conventional wind rms {:.4f} um\n",
        s_noisy.pos_max_um, s_noisy.pos_rms_um, t_noisy.pos_max_um, w_noisy.pos_fluct_rms_um,
        cc_wind);
  }
  if (!o.plot_dir.empty()) {
    std::filesystem::create_directories(o.plot_dir);
    std::vector<const Result*> rs;
    for (const auto& r : all) rs.push_back(r.get());
    writeTraces(o.plot_dir, rs);
    writeCrb(o.plot_dir, crbs);
    const std::string script = plotScript();
    if (script.empty()) throw std::runtime_error("precision --plot: precision_plot.py not found");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.plot_dir + "'";
    if (std::system(cmd.c_str()) != 0)
      throw std::runtime_error("precision --plot: " + cmd + " failed");
    if (!o.quiet) fmt::print("  figures: {}/precision_*.png\n", o.plot_dir);
  }
  printResult({{"slew_error_um_max", s_dec.pos_max_um},
               {"slew_error_urad_max", s_dec.rot_max_urad},
               {"conventional_slew_error_um_max", s_conv.pos_max_um},
               {"thermal_error_um_max", t_dec.pos_max_um},
               {"thermal_error_uncorrected_um_max", t_unc.pos_max_um},
               {"conventional_thermal_error_um_max", t_conv.pos_max_um},
               {"corrected_conventional_slew_error_um_max", cc_slew},
               {"corrected_conventional_thermal_error_um_max", cc_thermal},
               {"noisy_pose_error_um", s_noisy.pos_rms_um},
               {"wind_error_um_rms", w_dec.pos_fluct_rms_um},
               {"conventional_wind_error_um_rms", w_conv.pos_fluct_rms_um},
               {"compensation_error_um_max", c_dec.comp_error_um_max},
               {"exposure_compensation_steps", c_dec.exposure_steps},
               {"estimator_crb_ratio_max", crb_ratio}});
  return all_ok ? 0 : 1;
}

}  // namespace

Run addPrecision(CLI::App& bench) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = bench.add_subcommand(
      "precision",
      "Issue 17: decoupled vs conventional (and corrected conventional) through an elevation "
      "slew, a 10 K temperature ramp and wind, the planner's compensation, and the estimator "
      "against the Cramer-Rao bound; lockstep 1 kHz; exit 1 when a goal is missed");
  addOptions(*sub, *o);
  return [o] { return runPrecision(*o); };
}

}  // namespace hexapod::bench
