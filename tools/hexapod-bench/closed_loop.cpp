// hexapod-bench closed-loop: the decoupled-sensor law against the simulated hexapod in one
// process, lockstep at 1 kHz (sensor read -> FK -> setpoint -> controller -> plant step).
// Runs the decoupled law and the conventional baseline (PID on motor-encoder lengths), each
// with the nominal and a 10x softer actuator series stiffness, over six point-to-point
// moves; prints a side-by-side table and, as the last line, one JSON object.
// ~450 lines, one file: the scenario, its runs and its table are this subcommand's alone and
// read top to bottom in the order they run.
//
// Options: --geometry FILE (default deploy/geometry/example.pbtxt, searched from the working
// directory and from the executable's ../../), --delay N (cycles of transport delay for the
// main figures, default 0 = lockstep), --settle TIME (hold after each move, default 2s),
// --window TIME (averaging window at the end of each hold, default 0.2s), --elevation ANGLE
// (default 90deg), --mass-error F (controller payload mass = (1+F) x true, default 0), --quiet.
#include "bench.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod/control/conventional.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/example.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/trajectory/move.hpp"

#include "hexapod/cli/app.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::bench {

namespace {

constexpr double kDt = 1e-3;  // s, control period
constexpr double kDeg = M_PI / 180.0;

struct Options {
  std::string geometry;
  int delay = 0;
  double settle = 2.0;
  double window = 0.2;
  double elevation = 90 * kDeg;  // rad
  double mass_error = 0;
  bool quiet = false;
};

struct Setup {
  std::string source;  // where the geometry came from
  LegSet actuators;
  SensorGeometry sensors;
  Pose home;
  Eigen::Vector3d pivot;
  Payload payload;
  WorkspaceBox workspace;
  double stiffness = 2e8;
  double sensor_noise = 5e-9;  // m, 1 sigma (from the geometry file)
};

std::string findGeometry(const std::string& given) {
  return given.empty() ? findRepoFile("deploy/geometry/example.pbtxt") : given;
}

Setup loadSetup(const Options& o) {
  Setup s;
  const std::string path = findGeometry(o.geometry);
  if (!path.empty()) {
    const HexapodGeometry g = loadGeometry(path);
    s.source = path;
    s.actuators = g.actuators;
    s.sensors = g.sensors;
    s.home = g.home;
    s.pivot = g.pivot;
    s.payload = g.payload;
    s.workspace = g.workspace;
    if (g.actuator_axial_stiffness > 0) s.stiffness = g.actuator_axial_stiffness;
    if (g.sensor_noise > 0) s.sensor_noise = g.sensor_noise;
  } else {  // no file found: the same numbers from docs/architecture.md
    s.source = "built-in example (docs/architecture.md)";
    s.actuators = plant::example::actuators();
    s.sensors = makeGeneralGeometry(plant::example::sensors());
    s.home = plant::example::home();
    s.pivot = plant::example::pivot();
    s.payload = plant::example::payload();
    s.workspace.home = s.home;
    s.workspace.translation_half_range = Eigen::Vector3d::Constant(0.2);
    s.workspace.max_rotation = 10 * kDeg;
  }
  return s;
}

/// Six targets within +-50 mm and +-0.5 deg of home (pivot translation, rotation about it).
std::vector<Pose> targets(const Setup& s) {
  struct T {
    double x, y, z, rx, ry, rz;  // mm, deg
  };
  const T t[6] = {
      {50, 0, 0, 0, 0, 0},     {0, -50, 30, 0.5, 0, 0},         {-30, 40, -50, 0, -0.5, 0},
      {20, 20, 20, 0, 0, 0.5}, {-50, -50, 50, -0.3, 0.4, -0.5}, {10, -20, -10, 0.5, 0.5, 0.5}};
  std::vector<Pose> out;
  for (const T& p : t) {
    const Eigen::Quaterniond q = fromFixedXYZ({p.rx * kDeg, p.ry * kDeg, p.rz * kDeg});
    out.push_back(poseFromPivotMotion(s.home, s.pivot, 1e-3 * Eigen::Vector3d(p.x, p.y, p.z), q));
  }
  return out;
}

using control::pidFromBandwidth;

/// Decoupled law, inertia-weighted (the default): the PID outputs are sensor-length
/// accelerations (m/s^2), so every payload mode sees the same loop: crossover ~100 rad/s
/// (16 Hz), PI zeros at 20 rad/s. Robust to 5 cycles of delay in this plant.
control::Pid6Params weightedGains() { return pidFromBandwidth(100.0, 20.0, 10.0); }

/// The paper's law as written (PID output = virtual force, N). The virtual actuators see
/// effective masses of ~950 to ~7400 kg (eigenvalues of (J_s M^-1 J_s^T)^-1 at home), so one
/// gain set gives crossovers from ~210 rad/s (light modes) down to ~27 rad/s (heavy modes);
/// the PI zeros must stay below the slowest one, which makes settling slow.
control::Pid6Params plainGains() { return pidFromBandwidth(2e5, 6.0, 2e4); }

/// Conventional baseline on motor-encoder lengths (collocated with the light motor mass:
/// kd above ~1.5e5 N s/m goes unstable at 1 kHz).
control::Pid6Params conventionalGains() { return pidFromBandwidth(1e5, 4.0, 2e4); }

enum class Law { Decoupled, Conventional };

struct RunConfig {
  Law law = Law::Decoupled;
  bool weighted = true;  // decoupled: inertia-weighted PID (false: the paper's plain PID)
  double stiffness_scale = 1;
  int delay = 0;
  bool realistic_sensors = false;  // white noise + a +-3 um systematic error per channel
};

struct RunResult {
  double pose_error_um = 0;    // max over targets of the window-mean origin position error
  double pose_error_urad = 0;  // same for the rotation error
  double pivot_error_um = 0;
  double settle_time_s = 0;  // max over targets: move end -> error < 0.1 um for good
  double max_force_n = 0;
  double max_following_um = 0;  // max |desired - measured| (sensor or motor) during moves
  double deflection_um = 0;     // pose change the static spring deflection alone causes
  bool faulted = false;
  std::string fault;
  std::vector<double> per_target_um, per_target_urad;
};

/// Pose displacement (um, of the origin) that the static deflection F/k of the legs causes
/// at `pose`: J_a dx = -F/k.
double deflectionUm(const Setup& s, const Pose& pose, double k, const plant::Plant& sim) {
  const Vector6d f = sim.holdingForces(pose);
  const Matrix6d J = lengthJacobian(s.actuators, pose);
  const Vector6d dx = J.partialPivLu().solve(-f / k);
  return 1e6 * dx.head<3>().norm();
}

RunResult run(const Setup& s, const Options& o, const RunConfig& rc) {
  plant::PlantParams pp;
  pp.actuators = s.actuators;
  pp.sensors = s.sensors.legs;
  pp.payload = s.payload;
  pp.elevation = o.elevation;
  pp.actuator.stiffness = s.stiffness * rc.stiffness_scale;
  pp.initial_pose = s.home;  // sensors: the defaults, ideal (5 nm quantisation only)
  if (rc.realistic_sensors) {
    pp.sensor.noise_sigma = s.sensor_noise;
    pp.sensor.systematic_half_range = 3e-6;  // LC183 accuracy grade
    pp.sensor.seed = 7;
  }
  plant::Plant sim(pp);

  Payload ctl_payload = s.payload;
  ctl_payload.mass *= 1 + o.mass_error;

  control::DecoupledParams dp;
  dp.sensors = s.sensors.legs;
  dp.actuators = s.actuators;
  dp.payload = ctl_payload;
  dp.gravity = sim.gravity();
  dp.inertia_weighting = rc.weighted;
  dp.pid = rc.weighted ? weightedGains() : plainGains();
  dp.force_limit.setConstant(pp.actuator.force_limit);
  dp.max_following_error = 2e-3;
  dp.sensor_timeout = dp.setpoint_timeout = (rc.delay + 2) * kDt;
  control::DecoupledController dec(dp);

  control::ConventionalParams cp;
  cp.actuators = s.actuators;
  cp.payload = ctl_payload;
  cp.gravity = sim.gravity();
  cp.pid = conventionalGains();
  cp.force_limit.setConstant(pp.actuator.force_limit);
  cp.max_following_error = 2e-3;
  control::ConventionalController conv(cp);

  const ForwardKinematics fk(s.sensors, s.workspace);
  trajectory::MoveLimits limits;
  limits.translation = {0.02, 0.05, 0.5};    // m/s, m/s^2, m/s^3 (pivot)
  limits.rotation = {5e-3, 1.25e-2, 0.125};  // rad/s, rad/s^2, rad/s^3

  RunResult r;
  // Start-up: global FK without a prior.
  const plant::SensorReading first = sim.readSensors();
  const FkResult start = fk.solve(first.lengths);
  if (!start.ok())
    throw std::runtime_error(std::string("start-up FK failed: ") + toString(start.error));
  Pose estimate = start.pose();
  r.deflection_um = deflectionUm(s, s.home, pp.actuator.stiffness, sim);

  std::deque<control::ActuatorCommand> pipe(static_cast<std::size_t>(rc.delay),
                                            control::ActuatorCommand{});
  for (auto& c : pipe) c.force = sim.holdingForces(s.home);
  Pose from = s.home;
  double t = 0;
  bool enabled = false;
  for (const Pose& goal : targets(s)) {
    const trajectory::PointToPointMove move(from, goal, s.pivot, limits);
    const double t0 = t, t_end_move = t0 + move.duration();
    const double t_end = t_end_move + o.settle;
    Vector6d err_sum = Vector6d::Zero();
    double pos_sum = 0, rot_sum = 0, piv_sum = 0;
    int n_win = 0;
    double last_bad = t_end_move;
    while (t < t_end - 1e-9) {
      const plant::SensorReading reading = sim.readSensors();
      const FkResult est = fk.solve(reading.lengths, estimate, false);
      const bool valid = est.ok() && reading.allOk();
      if (valid) estimate = est.pose();
      const trajectory::PoseSample sp = move.sample(t - t0);

      control::ActuatorCommand cmd;
      if (rc.law == Law::Decoupled) {
        control::DecoupledInput in;
        in.now = t;
        in.sensor_time = reading.time;
        in.measured_lengths = reading.lengths;
        in.sensors_ok = reading.allOk();
        in.pose = estimate;
        in.pose_valid = valid;
        in.setpoint_time = t;
        in.desired_lengths = legLengths(s.sensors.legs, sp.pose);
        in.desired_rates = lengthJacobian(s.sensors.legs, sp.pose) * sp.velocity;
        in.desired_acceleration = sp.acceleration;
        if (!enabled) enabled = dec.enable();
        cmd = dec.update(in);
        if (dec.state() == control::ControllerState::Fault && !r.faulted) {
          r.faulted = true;
          r.fault = control::toString(dec.fault());
        }
        if (t < t_end_move)
          r.max_following_um =
              std::max(r.max_following_um, 1e6 * dec.lengthError().cwiseAbs().maxCoeff());
      } else {
        control::ConventionalInput in;
        in.now = t;
        in.sample_time = t;
        in.motor_lengths = sim.motorPositions();
        in.encoders_ok = true;
        in.setpoint_time = t;
        in.desired_pose = sp.pose;
        in.desired_rates = lengthJacobian(s.actuators, sp.pose) * sp.velocity;
        in.desired_acceleration = sp.acceleration;
        if (!enabled) enabled = conv.enable();
        cmd = conv.update(in);
        if (conv.state() == control::ControllerState::Fault && !r.faulted) {
          r.faulted = true;
          r.fault = control::toString(conv.fault());
        }
        if (t < t_end_move)
          r.max_following_um =
              std::max(r.max_following_um, 1e6 * conv.lengthError().cwiseAbs().maxCoeff());
      }
      pipe.push_back(cmd);
      const control::ActuatorCommand applied = pipe.front();
      pipe.pop_front();
      sim.setBrake(applied.mode == control::ActuatorMode::Brake);
      r.max_force_n = std::max(r.max_force_n, applied.force.cwiseAbs().maxCoeff());
      sim.step(applied.force, kDt);
      t += kDt;

      // Error of the true pose against the command (the goal) after this step.
      const Pose truth = sim.truePose();
      const Vector6d d = difference(truth, goal);
      const double pos_um = 1e6 * d.head<3>().norm();
      if (t > t_end_move && pos_um > 0.1) last_bad = t;
      if (t > t_end - o.window) {
        err_sum += d;
        pos_sum += pos_um;
        rot_sum += 1e6 * d.tail<3>().norm();
        piv_sum += 1e6 * (truth.toBase(s.pivot) - goal.toBase(s.pivot)).norm();
        ++n_win;
      }
    }
    const double pos = n_win ? pos_sum / n_win : 0, rot = n_win ? rot_sum / n_win : 0;
    r.per_target_um.push_back(pos);
    r.per_target_urad.push_back(rot);
    r.pose_error_um = std::max(r.pose_error_um, pos);
    r.pose_error_urad = std::max(r.pose_error_urad, rot);
    r.pivot_error_um = std::max(r.pivot_error_um, n_win ? piv_sum / n_win : 0);
    r.settle_time_s = std::max(r.settle_time_s, last_bad - t_end_move);
    from = goal;
  }
  return r;
}

void addOptions(CLI::App& sub, Options& o) {
  namespace cli = hexapod::cli;
  sub.add_option("--geometry", o.geometry, "Geometry file; default: deploy/geometry/example.pbtxt")
      ->type_name("FILE");
  sub.add_option("--delay", o.delay, "Cycles of transport delay for the main figures (0: lockstep)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10));
  cli::addQuantity(sub, "--settle", o.settle, cli::Dimension::Time, "Hold after each move",
                   {0, 1e-3, 600.0, "s"});
  cli::addQuantity(sub, "--window", o.window, cli::Dimension::Time,
                   "Averaging window at the end of each hold (less than --settle)",
                   {0, 1e-3, 600.0, "s"});
  cli::addQuantity(sub, "--elevation", o.elevation, cli::Dimension::Angle,
                   "Telescope elevation (90deg: zenith)", {0, 0.0, 90 * kDeg, "deg"});
  sub.add_option("--mass-error", o.mass_error,
                 "Relative payload mass error of the controller's model: (1+F) x the true mass")
      ->capture_default_str()
      ->check(CLI::Range(-0.9, 10.0));
  sub.add_flag("--quiet", o.quiet, "Only the JSON line");
}

void printRow(const char* name, const RunResult& r) {
  fmt::print("  {:<36} {:>12.4f} {:>10.4f} {:>9.3f} {:>9.0f} {:>10.1f}  {}\n", name,
             r.pose_error_um, r.pose_error_urad, r.settle_time_s, r.max_force_n, r.max_following_um,
             r.faulted ? r.fault.c_str() : "ok");
}

int runClosedLoop(const Options& o) {
  if (!(o.settle > o.window))
    throw std::invalid_argument("closed-loop: --settle must be longer than --window");
  const Setup s = loadSetup(o);
  const RunResult stiff = run(s, o, {Law::Decoupled, true, 1.0, o.delay});
  const RunResult soft = run(s, o, {Law::Decoupled, true, 0.1, o.delay});
  const RunResult cstiff = run(s, o, {Law::Conventional, true, 1.0, o.delay});
  const RunResult csoft = run(s, o, {Law::Conventional, true, 0.1, o.delay});
  // The DDS loop adds about one cycle of transport delay: the same law with one more cycle.
  const int d1 = o.delay + 1;
  const RunResult dstiff = run(s, o, {Law::Decoupled, true, 1.0, d1});
  const RunResult dsoft = run(s, o, {Law::Decoupled, true, 0.1, d1});
  // The paper's law without inertia weighting, for comparison.
  const RunResult pstiff = run(s, o, {Law::Decoupled, false, 1.0, o.delay});
  const RunResult psoft = run(s, o, {Law::Decoupled, false, 0.1, o.delay});
  // Real sensors: noise and the +-3 um accuracy grade, uncalibrated.
  const RunResult real = run(s, o, {Law::Decoupled, true, 1.0, o.delay, true});
  const RunResult* all[] = {&stiff, &soft,   &cstiff, &csoft, &dstiff,
                            &dsoft, &pstiff, &psoft,  &real};
  int faults = 0;
  double max_force = 0;
  for (const RunResult* r : all) {
    faults += r->faulted ? 1 : 0;
    max_force = std::max(max_force, r->max_force_n);
  }

  if (!o.quiet) {
    fmt::print(
        "closed-loop: lockstep 1 kHz, geometry {}, payload {:.0f} kg, elevation {:.1f} deg,\n"
        "  6 moves within +-50 mm / +-0.5 deg, hold {:.2f} s after each, error of the true\n"
        "  pose vs the command = mean over the last {:.2f} s, worst move; ideal sensors (5 nm\n"
        "  quantisation); transport delay {} cycle(s) unless noted\n",
        s.source.c_str(), s.payload.mass, o.elevation / kDeg, o.settle, o.window, o.delay);
    fmt::print("  {:<36} {:>12} {:>10} {:>9} {:>9} {:>10}  {}\n", "case", "pose err um", "err urad",
               "settle s", "max F N", "follow um", "state");
    printRow("decoupled, stiff", stiff);
    printRow("decoupled, soft (k/10)", soft);
    printRow("conventional, stiff", cstiff);
    printRow("conventional, soft (k/10)", csoft);
    printRow(fmt::format("decoupled, stiff, delay {}", d1).c_str(), dstiff);
    printRow(fmt::format("decoupled, soft, delay {}", d1).c_str(), dsoft);
    printRow("decoupled plain PID, stiff", pstiff);
    printRow("decoupled plain PID, soft", psoft);
    printRow(fmt::format("decoupled, {:.0f} nm noise, +-3 um syst.", 1e9 * s.sensor_noise).c_str(),
             real);
    fmt::print(
        "  static leg deflection F/k moves the platform by {:.2f} um (stiff) / {:.2f} um "
        "(soft) at home\n",
        stiff.deflection_um, soft.deflection_um);
    fmt::print(
        "  decoupled soft - stiff: {:+.4f} um (target: within 0.1); conventional soft - "
        "stiff: {:+.2f} um (target: >= the deflection difference, {:.2f})\n",
        soft.pose_error_um - stiff.pose_error_um, csoft.pose_error_um - cstiff.pose_error_um,
        soft.deflection_um - stiff.deflection_um);
  }
  printResult({{"pose_error_um", stiff.pose_error_um},
               {"pose_error_urad", stiff.pose_error_urad},
               {"soft_pose_error_um", soft.pose_error_um},
               {"conventional_pose_error_um", cstiff.pose_error_um},
               {"conventional_soft_pose_error_um", csoft.pose_error_um},
               {"soft_pose_error_urad", soft.pose_error_urad},
               {"pivot_error_um", stiff.pivot_error_um},
               {"settle_time_s", stiff.settle_time_s},
               {"soft_settle_time_s", soft.settle_time_s},
               {"max_force_n", max_force},
               {"deflection_um", stiff.deflection_um},
               {"soft_deflection_um", soft.deflection_um},
               {"delay_cycles", o.delay},
               {"delayed_cycles", d1},
               {"delayed_pose_error_um", dstiff.pose_error_um},
               {"delayed_pose_error_urad", dstiff.pose_error_urad},
               {"delayed_soft_pose_error_um", dsoft.pose_error_um},
               {"delayed_settle_time_s", dstiff.settle_time_s},
               {"plain_pid_pose_error_um", pstiff.pose_error_um},
               {"plain_pid_pose_error_urad", pstiff.pose_error_urad},
               {"plain_pid_soft_pose_error_um", psoft.pose_error_um},
               {"plain_pid_settle_time_s", pstiff.settle_time_s},
               {"real_sensors_pose_error_um", real.pose_error_um},
               {"real_sensors_pose_error_urad", real.pose_error_urad},
               {"faults", faults}});
  // Exit status: the decoupled law must not fault (the baseline may, e.g. with long delays).
  const bool decoupled_ok = !stiff.faulted && !soft.faulted && !dstiff.faulted && !dsoft.faulted &&
                            !pstiff.faulted && !psoft.faulted && !real.faulted;
  return decoupled_ok ? 0 : 1;
}

}  // namespace

Run addClosedLoop(CLI::App& bench) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = bench.add_subcommand(
      "closed-loop",
      "The decoupled-sensor law and the conventional baseline against the simulated hexapod, "
      "lockstep at 1 kHz, over six point-to-point moves");
  addOptions(*sub, *o);
  return [o] { return runClosedLoop(*o); };
}

}  // namespace hexapod::bench
