// hexapod-bench trajectory: the Planner driving the decoupled-sensor law against the simulated
// hexapod in one process, lockstep at 1 kHz (sensor read -> FK -> planner step -> controller
// -> plant step), ideal sensors (5 nm quantisation).
//   (a) a 50 mm / 0.5 deg straight-line move (translation and rotation combined): the largest
//       distance of the TRUE pivot from the straight line and of the true rotation from the
//       single rotation axis, during the move (accept -> completed); limit violations = 1 kHz
//       setpoint samples whose pivot velocity / acceleration / jerk or angular velocity /
//       acceleration / jerk (finite differences) exceed the active limits by more than 1e-9
//       relative plus the rounding floor of the differences (8 ulp of the pivot's coordinates
//       / dt^3 for jerk: a jerk phase runs exactly at the limit). The same move again without
//       the actuators' Coulomb friction (extra keys no_coulomb_*) separates the loop's reaction
//       to that friction, whose wrench is not along the motion, from the path itself.
//   (b) a 20 Hz stream of a slow sky-like path (mm drift, 1e-4 rad tilts over tens of s),
//       sample times 0.1 s ahead of sending: the largest error of the true pose against the
//       analytic path after --settle s; then the stream stops and must end in a controlled
//       stop (the track completes, the setpoint decelerates within the limits, ends at rest).
// The law runs the actuator friction feed-forward (DecoupledParams::friction_feed_forward) with the
// plant's own viscous / Coulomb constants times --friction-ff-scale F (default 1; 0.7 / 1.3: an
// identification 30 % off; 0: off); each run's model is its own plant's (the no-Coulomb run's
// has no Coulomb term either, so that run still shows the loop and the path alone).
// --ff-inertia adds the feed-forward's inertial term (the plant's reflected mass x the planned
// actuator acceleration).
// Options (`hexapod-bench trajectory --help`): --geometry FILE, --track-seconds TIME (default
// 30s), --settle TIME (default 2s), --friction-ff-scale F, --translation V,A,J and --rotation
// V,A,J with units (default: the deployed planner's initial limits,
// 10mm/s,20mm/s^2,100mm/s^3 and 5mrad/s,10mrad/s^2,50mrad/s^3), --quiet.
#include "bench.hpp"
#include "trajectory_sim.hpp"

#include "hexapod/cli/app.hpp"
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/inverse.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/tcs/planner.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace hexapod::bench {

namespace {

namespace cli = hexapod::cli;
namespace tj = hexapod::trajectory;
namespace tcs = hexapod::tcs;
using traj::LimitMonitor;
using traj::Sim;
using traj::skyPath;

constexpr double kDeg = M_PI / 180;

struct Options {
  std::string geometry;
  // deploy/services/trajectory_planner.pbtxt's initial limits (m/s, m/s^2, m/s^3; rad/...).
  tj::Limits translation{0.01, 0.02, 0.1}, rotation{0.005, 0.01, 0.05};
  double track_seconds = 30;
  double settle = 2;
  double friction_ff_scale = 1;
  bool ff_inertia = false;
  bool quiet = false;
};

std::string findGeometry(const std::string& given) {
  if (!given.empty()) return given;
  const std::string found = findRepoFile("deploy/geometry/example.pbtxt");
  if (found.empty())
    throw std::runtime_error(
        "trajectory: deploy/geometry/example.pbtxt not found (give --geometry FILE)");
  return found;
}

// "V,A,J": velocity, acceleration and jerk, each with its unit ("10mm/s,20mm/s^2,100mm/s^3").
tj::Limits limits(const std::string& v, cli::Dimension dim) {
  tj::Limits l;
  double* out[3] = {&l.velocity, &l.acceleration, &l.jerk};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = v.find(',', start);
    if ((i < 2) != (comma != std::string::npos))
      throw cli::QuantityError("'" + v + "': expected VELOCITY,ACCELERATION,JERK (three values)");
    const std::string part = v.substr(start, i < 2 ? comma - start : std::string::npos);
    *out[i] = cli::parseQuantity(part, dim, i + 1);
    if (!(*out[i] > 0)) throw cli::QuantityError("'" + part + "': must be > 0");
    start = comma + 1;
  }
  return l;
}

void addOptions(CLI::App& sub, Options& o) {
  sub.add_option("--geometry", o.geometry, "Geometry file; default: deploy/geometry/example.pbtxt")
      ->type_name("FILE");
  cli::addQuantity(sub, "--track-seconds", o.track_seconds, cli::Dimension::Time,
                   "How long the 20 Hz tracking stream runs (longer than --settle + 1 s)",
                   {0, 1.0, 3600.0, "s"});
  cli::addQuantity(sub, "--settle", o.settle, cli::Dimension::Time,
                   "Tracking errors count from this long after the stream starts",
                   {0, 0.0, 3600.0, "s"});
  sub.add_option("--friction-ff-scale", o.friction_ff_scale,
                 "Friction feed-forward = F x the plant's own constants (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  sub.add_flag("--ff-inertia", o.ff_inertia,
               "Add the feed-forward's inertial term (reflected mass x planned acceleration)");
  sub.add_flag("--quiet", o.quiet, "Only the JSON line");
  const auto limitsOption = [&sub](const std::string& name, tj::Limits& out, cli::Dimension dim,
                                   const std::string& what, const std::string& example) {
    sub.add_option_function<std::string>(
           name,
           [name, &out, dim](const std::string& v) {
             try {
               out = limits(v, dim);
             } catch (const cli::QuantityError& e) {
               throw CLI::ValidationError(name, e.what());
             }
           },
           what + " limits VELOCITY,ACCELERATION,JERK, each with its unit (" + cli::unitList(dim) +
               " per s, s^2, s^3); default: the deployed planner's, " + example)
        ->type_name("V,A,J");
  };
  limitsOption("--translation", o.translation, cli::Dimension::Length, "Pivot translation",
               "10mm/s,20mm/s^2,100mm/s^3");
  limitsOption("--rotation", o.rotation, cli::Dimension::Angle, "Rotation",
               "5mrad/s,10mrad/s^2,50mrad/s^3");
}

int runTrajectory(const Options& o) {
  if (!(o.track_seconds > o.settle + 1))
    throw std::invalid_argument("trajectory: need --track-seconds > --settle + 1s");
  const HexapodGeometry g = loadGeometry(findGeometry(o.geometry));

  tcs::PlannerConfig pc;
  pc.geometry = g;
  pc.hard_limits.motion.translation = o.translation;
  pc.hard_limits.motion.rotation = o.rotation;
  pc.hard_limits.workspace.translation_half_range = g.workspace.translation_half_range;
  pc.hard_limits.workspace.max_rotation = g.workspace.max_rotation;
  pc.initial_limits = pc.hard_limits;
  pc.max_sensor_condition = 100;

  plant::PlantParams pp;
  pp.actuators = g.actuators;
  pp.sensors = g.sensors.legs;
  pp.payload = g.payload;
  pp.elevation = 90 * kDeg;
  if (g.actuator_axial_stiffness > 0) pp.actuator.stiffness = g.actuator_axial_stiffness;
  pp.initial_pose = g.home;  // sensors: the defaults, ideal (5 nm quantisation only)
  struct MoveFigures {
    double dev_t = 0, dev_r = 0, time = 0;
    bool ok = false;
    LimitMonitor lm;
  };
  // Enable, hold 0.5 s, move; returns the figures and the simulation (tracking goes on in it).
  auto moveRun = [&](const plant::PlantParams& pp, MoveFigures& f) {
    plant::ActuatorParams model = pp.actuator;
    if (!o.ff_inertia) model.reflected_mass = 0;
    auto owned = std::make_unique<Sim>(pc, pp, g, model, o.friction_ff_scale);
    Sim& sim = *owned;
    const FkResult start = sim.fk.solve(sim.plant.readSensors().lengths);
    if (!start.ok())
      throw std::runtime_error(std::string("start-up FK failed: ") + toString(start.error));
    sim.estimate = start.pose();

    sim.step();
    tcs::Command c;
    c.kind = tcs::CommandKind::Enable;
    if (sim.send(c).result != tcs::AckResult::Completed)
      throw std::runtime_error("enable rejected");
    for (int i = 0; i < 500; ++i) sim.step();

    // (a) the move
    const tj::UserFrame frame(g.home, g.pivot);
    const Pose start_pose = sim.planner.status().commanded_base;
    tcs::Command mv;
    mv.kind = tcs::CommandKind::MoveAbsolute;
    mv.target.translation = 0.05 * Eigen::Vector3d(3, -2, 1).normalized();
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -1).normalized();
    const FixedXYZ r = toFixedXYZ(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * kDeg, axis)));
    mv.target.rotation = Eigen::Vector3d(r.rx, r.ry, r.rz);
    const tcs::Ack acc = sim.send(mv);
    if (acc.result != tcs::AckResult::Accepted)
      throw std::runtime_error("move rejected: " + acc.reason);
    const Pose goal = frame.toBase(mv.target);
    const Eigen::Vector3d c0 = start_pose.toBase(g.pivot),
                          dir = (goal.toBase(g.pivot) - c0).normalized();
    const Eigen::AngleAxisd full(goal.rotation * start_pose.rotation.conjugate());
    LimitMonitor lm;
    lm.limits = pc.initial_limits.motion;
    lm.pivot = g.pivot;
    double dev_t = 0, dev_r = 0;
    const double t_move = sim.t;
    while (!sim.final(acc.command_id) && sim.t < t_move + 60) {
      sim.step();
      lm.add(sim.last.sample.pose);
      const Pose truth = sim.plant.truePose();
      const Eigen::Vector3d d = truth.toBase(g.pivot) - c0;
      dev_t = std::max(dev_t, (d - d.dot(dir) * dir).norm());
      const Eigen::AngleAxisd rel(truth.rotation * start_pose.rotation.conjugate());
      const double along = (rel.angle() * rel.axis()).dot(full.axis());
      const Eigen::Quaterniond on_axis(Eigen::AngleAxisd(along, full.axis()));
      dev_r = std::max(dev_r,
                       on_axis.angularDistance(truth.rotation * start_pose.rotation.conjugate()));
    }
    const auto move_ack = sim.final(acc.command_id);
    f.ok = move_ack && move_ack->result == tcs::AckResult::Completed;
    f.time = sim.t - t_move;
    f.dev_t = dev_t;
    f.dev_r = dev_r;
    f.lm = lm;
    for (int i = 0; i < 1000; ++i) sim.step();
    return owned;
  };
  MoveFigures mf, nc;
  const auto owned = moveRun(pp, mf);
  Sim& sim = *owned;
  // The same move without the actuators' Coulomb friction: what is left is the loop and the
  // path itself (the friction's wrench is not along the motion).
  plant::PlantParams pp_nc = pp;
  pp_nc.actuator.coulomb_friction = 0;
  moveRun(pp_nc, nc);
  const bool move_ok = mf.ok;
  const double move_time = mf.time, dev_t = mf.dev_t, dev_r = mf.dev_r;
  const LimitMonitor& lm = mf.lm;
  const tj::UserFrame frame(g.home, g.pivot);

  // (b) tracking
  const tj::UserPose u0 = sim.planner.status().target;
  tcs::Command tc;
  tc.kind = tcs::CommandKind::Track;
  tc.track_id = 1;
  const tcs::Ack tacc = sim.send(tc);
  if (tacc.result != tcs::AckResult::Accepted)
    throw std::runtime_error("track rejected: " + tacc.reason);
  const double t0 = sim.t, lead = 0.1, rate = 20;
  double next = t0;
  std::uint64_t seq = 0;
  int refused = 0;
  double trk_t = 0, trk_r = 0, last_bad = t0;
  while (sim.t < t0 + o.track_seconds) {
    while (next <= sim.t + lead) {
      if (!sim.planner.track({1, ++seq, next, skyPath(u0, next - t0)}, sim.t).empty()) ++refused;
      next += 1 / rate;
    }
    sim.step();
    const Pose want = frame.toBase(skyPath(u0, sim.t - t0));  // the plant is now at sim.t
    const Pose truth = sim.plant.truePose();
    const double et = (truth.toBase(g.pivot) - want.toBase(g.pivot)).norm(),
                 er = rotationDistance(truth, want);
    if (et > 2e-6 || er > 2e-6) last_bad = sim.t;
    if (sim.t > t0 + o.settle) {
      trk_t = std::max(trk_t, et);
      trk_r = std::max(trk_r, er);
    }
  }
  // Stop the stream: the planner extrapolates, then stops under control.
  const double t_last = next - 1 / rate;
  LimitMonitor sm;
  sm.limits = pc.initial_limits.motion;
  sm.pivot = g.pivot;
  while (!sim.final(tacc.command_id) && sim.t < t_last + 10) {
    sim.step();
    sm.add(sim.last.sample.pose);
  }
  const auto track_ack = sim.final(tacc.command_id);
  for (int i = 0; i < 500; ++i) {
    sim.step();
    sm.add(sim.last.sample.pose);
  }
  const bool stop_ok = track_ack && track_ack->result == tcs::AckResult::Completed &&
                       sim.planner.state() == tcs::PlannerState::EnabledIdle &&
                       sm.violations == 0 && sim.last.sample.velocity.norm() == 0 &&
                       sim.plant.trueTwist().head<3>().norm() < 1e-6;
  const bool fault = sim.law.state() == control::ControllerState::Fault;

  if (!o.quiet) {
    fmt::print(
        "trajectory: lockstep 1 kHz, geometry {}, payload {:.0f} kg, decoupled law "
        "(inertia-weighted), "
        "friction feed-forward x{:.2f} of the plant's constants, ideal sensors (5 nm)\n",
        g.source.c_str(), g.payload.mass, o.friction_ff_scale);
    fmt::print(
        "  (a) move 50 mm / 0.5 deg: {} in {:.3f} s; true pivot off the line max {:.4f} um, "
        "rotation "
        "off "
        "the axis max {:.4f} urad; setpoint limit violations {} (max ratio v {:.6f} a {:.6f} j "
        "{:.6f}, w "
        "{:.6f} "
        "alpha {:.6f} jerk {:.6f})\n",
        move_ok ? "completed" : "NOT completed", move_time, 1e6 * dev_t, 1e6 * dev_r, lm.violations,
        lm.ratio[0], lm.ratio[1], lm.ratio[2], lm.ratio[3], lm.ratio[4], lm.ratio[5]);
    fmt::print(
        "      without the actuators' Coulomb friction ({:.0f} N): {:.4f} um / {:.4f} urad off the "
        "line "
        "/ axis\n",
        pp.actuator.coulomb_friction, 1e6 * nc.dev_t, 1e6 * nc.dev_r);
    fmt::print(
        "  (b) 20 Hz stream for {:.0f} s ({} samples refused): true pose vs path after {:.1f} s "
        "max "
        "{:.4f} um / "
        "{:.4f} urad, within 2 um / 2 urad from {:.3f} s; stream stopped at t+{:.1f} s: {} ({}), "
        "stop "
        "violations {}\n",
        o.track_seconds, refused, o.settle, 1e6 * trk_t, 1e6 * trk_r, last_bad - t0, t_last - t0,
        stop_ok ? "controlled stop" : "NOT a controlled stop",
        track_ack ? track_ack->reason.c_str() : "no final ack", sm.violations);
  }
  printResult({{"path_deviation_um", 1e6 * dev_t},
               {"path_deviation_urad", 1e6 * dev_r},
               {"limit_violations", lm.violations},
               {"tracking_error_um", 1e6 * trk_t},
               {"tracking_error_urad", 1e6 * trk_r},
               {"move_completed", move_ok},
               {"move_time_s", move_time},
               {"tracking_settle_s", last_bad - t0},
               {"stream_stop_ok", stop_ok},
               {"stop_limit_violations", sm.violations},
               {"refused_samples", refused},
               {"controller_fault", fault},
               {"no_coulomb_path_deviation_um", 1e6 * nc.dev_t},
               {"no_coulomb_path_deviation_urad", 1e6 * nc.dev_r},
               {"friction_ff_scale", o.friction_ff_scale}});
  return move_ok && stop_ok && !fault ? 0 : 1;
}

}  // namespace

Run addTrajectory(CLI::App& bench) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = bench.add_subcommand(
      "trajectory",
      "The planner driving the decoupled law against the simulated hexapod, lockstep at 1 kHz: "
      "a straight-line move and a 20 Hz tracking stream");
  addOptions(*sub, *o);
  return [o] { return runTrajectory(*o); };
}

}  // namespace hexapod::bench
