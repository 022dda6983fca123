// hexapod-bench fk: forward kinematics speed and accuracy over a sweep of poses of the example
// geometry (issue 2 section 5). Not a test: prints figures, last line one JSON object.
//
//   hexapod-bench fk [--geometry FILE] [--similar-geometry FILE] [--poses N] [--repeat R]
//
// similar: SimilarForwardKinematics::track (all closed-form branches, nearest the previous
// estimate selected, Gauss-Newton polish of the selected one) on the 'similar' sensors of
// paper_similar.pbtxt, over poses that avoid that layout's singular set (tilt and yaw of at
// least 20 mrad: at home and pure tilts it cannot be accurate, design point 4, docs/kinematics.md).
// general: GeneralForwardKinematics::track from the previous estimate on example.pbtxt's
// sensors over the whole workspace (+-0.2 m, +-10 deg, through home). Timings exclude the
// condition number (reported separately as *_with_condition_median_us; since issue 11 the
// conditionBound() of one LU, no SVD).
// *_tracking_*: the estimator's real case, servo tracking: the same closed paths walked at
// 1 kHz at the planner's hard limits (0.02 m/s, 5 mrad/s, deploy/services/
// trajectory_planner.pbtxt), in 10 windows of 2000 steps spread over the path; each solve
// starts from the previous estimate, ~20 um / ~5 urad away.
#include "bench.hpp"

#include "hexapod/config/geometry_config.hpp"
#include "hexapod/kinematics/forward.hpp"

#include <fmt/core.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace hexapod::bench {
namespace {

std::string findGeometry(const std::string& name) {
  const std::string found = findRepoFile("deploy/geometry/" + name);
  if (found.empty())
    throw std::runtime_error("cannot find deploy/geometry/" + name +
                             " (run from the repository root or pass --geometry)");
  return found;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Smooth closed path through the workspace, t in [0, 2 pi): translations up to +-half,
/// rotations (fixed axes) up to +-rot. With `regular`, tilt and yaw stay >= 20 mrad.
struct Path {
  Pose home;
  Eigen::Vector3d pivot;
  double half, rot;
  bool regular;
  Pose at(double t) const {
    const Eigen::Vector3d dp(half * std::sin(t), half * std::sin(2 * t + 0.3),
                             half * std::sin(3 * t + 0.7));
    Eigen::Quaterniond q;
    if (regular) {
      const double tilt = 0.02 + (rot - 0.02) * 0.5 * (1 + std::sin(5 * t));
      const double yaw = 0.02 + (rot - 0.02) * 0.5 * (1 + std::cos(3 * t));  // no jump through 0
      const double az = 2 * t;
      q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
          Eigen::Quaterniond(
              Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(az), std::sin(az), 0)));
    } else {
      q = fromFixedXYZ(
          {rot * std::sin(2 * t), rot * std::sin(3 * t + 1.0), rot * std::sin(t + 2.0)});
    }
    return poseFromPivotMotion(home, pivot, dp, q);
  }
};

std::vector<Pose> sweep(const Path& path, int n) {
  std::vector<Pose> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) out.push_back(path.at(2 * M_PI * k / n));
  return out;
}

/// Servo tracking: `windows` stretches of `steps` consecutive 1 kHz samples, spread evenly
/// over the path, each step as long as the speed limits allow (the slower of translation
/// and rotation). Returned as one list; every window starts with one extra lead-in pose.
std::vector<Pose> servo(const Path& path, int windows, int steps, double v_max, double w_max,
                        std::vector<char>& timed) {
  constexpr double dt = 1e-3;  // s, the loop period
  std::vector<Pose> out;
  timed.clear();
  for (int w = 0; w < windows; ++w) {
    double t = 2 * M_PI * w / windows;
    for (int k = 0; k <= steps; ++k) {
      const Pose p = path.at(t);
      out.push_back(p);
      timed.push_back(k > 0);  // the lead-in pose only seeds the window
      // Path speed by a small finite difference, then the parameter step for one period.
      const double h = 1e-6;
      const Pose q = path.at(t + h);
      const double v = (q.position - p.position).norm() / h;
      const double om = rotationDistance(q, p) / h;
      t += dt / std::max({v / v_max, om / w_max, 1e-12});
    }
  }
  return out;
}

struct Figures {
  double median_us = 0, median_with_condition_us = 0, max_pos = 0, max_rot = 0;
  int failures = 0;
};

/// Each solve starts from the previous estimate (the last pose of the list for the first).
/// `timed` (optional, one flag per pose): only flagged solves are timed and checked.
template <class Solve>
Figures run(const std::vector<Pose>& poses, const LegSet& legs, int repeat, Solve solve,
            const std::vector<char>* timed = nullptr) {
  using clock = std::chrono::steady_clock;
  std::vector<Vector6d> lengths;
  lengths.reserve(poses.size());
  for (const auto& p : poses) lengths.push_back(legLengths(legs, p));
  Figures f;
  std::vector<double> times, times_c;
  times.reserve(poses.size() * static_cast<std::size_t>(repeat));
  for (int r = 0; r < repeat; ++r) {
    Pose prev = poses.back();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (timed && !(*timed)[i]) {
        prev = poses[i];  // a window's lead-in: the estimate there is taken as exact
        continue;
      }
      const auto t0 = clock::now();
      const FkResult res = solve(lengths[i], prev, false);
      const auto t1 = clock::now();
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (!res.ok()) {
        ++f.failures;
        continue;
      }
      prev = res.pose();
      if (r == 0) {
        f.max_pos = std::max(f.max_pos, (prev.position - poses[i].position).norm());
        f.max_rot = std::max(f.max_rot, rotationDistance(prev, poses[i]));
      }
    }
  }
  Pose prev = poses.back();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (timed && !(*timed)[i]) {
      prev = poses[i];
      continue;
    }
    const auto t0 = clock::now();
    const FkResult res = solve(lengths[i], prev, true);
    const auto t1 = clock::now();
    times_c.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (res.ok()) prev = res.pose();
  }
  f.median_us = median(times);
  f.median_with_condition_us = median(times_c);
  return f;
}

struct FkOptions {
  std::string geometry_file, similar_file;
  int n = 2000, repeat = 5;
};

int runFk(FkOptions o) {
  std::string& geometry_file = o.geometry_file;
  std::string& similar_file = o.similar_file;
  const int n = o.n, repeat = o.repeat;
  if (geometry_file.empty()) geometry_file = findGeometry("example.pbtxt");
  if (similar_file.empty()) similar_file = findGeometry("paper_similar.pbtxt");
  const HexapodGeometry g = loadGeometry(geometry_file);
  const HexapodGeometry gs = loadGeometry(similar_file);
  if (g.sensors.layout != SensorLayout::General)
    throw std::runtime_error(geometry_file + ": sensors are not 'general'");
  if (gs.sensors.layout != SensorLayout::Similar)
    throw std::runtime_error(similar_file + ": sensors are not 'similar'");

  const double half = g.workspace.translation_half_range.minCoeff();
  const double rot = g.workspace.max_rotation;
  const Path path_general{g.home, g.pivot, half, rot, false};
  const Path path_similar{gs.home, gs.pivot, half, rot, true};
  const auto poses_general = sweep(path_general, n);
  const auto poses_similar = sweep(path_similar, n);
  constexpr double kServoVelocity = 0.02,
                   kServoRate = 5e-3;  // m/s, rad/s: the planner's hard limits
  std::vector<char> timed_general, timed_similar;
  const auto servo_general =
      servo(path_general, 10, 2000, kServoVelocity, kServoRate, timed_general);
  const auto servo_similar =
      servo(path_similar, 10, 2000, kServoVelocity, kServoRate, timed_similar);

  const GeneralForwardKinematics general(g.sensors.legs, g.workspace);
  const SimilarForwardKinematics similar(gs.sensors, gs.workspace);

  const Figures fs =
      run(poses_similar, gs.sensors.legs, repeat,
          [&](const Vector6d& l, const Pose& prev, bool c) { return similar.track(l, prev, c); });
  const Figures fg =
      run(poses_general, g.sensors.legs, repeat,
          [&](const Vector6d& l, const Pose& prev, bool c) { return general.track(l, prev, c); });

  const Figures ts = run(
      servo_similar, gs.sensors.legs, repeat,
      [&](const Vector6d& l, const Pose& prev, bool c) { return similar.track(l, prev, c); },
      &timed_similar);
  const Figures tg = run(
      servo_general, g.sensors.legs, repeat,
      [&](const Vector6d& l, const Pose& prev, bool c) { return general.track(l, prev, c); },
      &timed_general);

  fmt::print("geometry {} (general sensors), {} (similar sensors, cond(Q) {:.3g})\n",
             geometry_file.c_str(), similar_file.c_str(), similar.qCondition());
  fmt::print("{} poses x {} repeats, +-{:.3g} m, +-{:.3g} rad\n", n, repeat, half, rot);
  fmt::print(
      "similar closed form (8 branches, select, polish): median {:.3f} us ({:.3f} us with "
      "condition), "
      "max error {:.3g} m / {:.3g} rad, failures {}\n",
      fs.median_us, fs.median_with_condition_us, fs.max_pos, fs.max_rot, fs.failures);
  fmt::print(
      "general Gauss-Newton from previous pose:          median {:.3f} us ({:.3f} us with "
      "condition), "
      "max error {:.3g} m / {:.3g} rad, failures {}\n",
      fg.median_us, fg.median_with_condition_us, fg.max_pos, fg.max_rot, fg.failures);
  fmt::print("servo tracking, 1 kHz at {:.3g} m/s / {:.3g} rad/s, 10 x 2000 steps x {} repeats:\n",
             kServoVelocity, kServoRate, repeat);
  fmt::print(
      "  similar closed form: median {:.3f} us ({:.3f} us with condition), max error {:.3g} m / "
      "{:.3g} "
      "rad, failures {}\n",
      ts.median_us, ts.median_with_condition_us, ts.max_pos, ts.max_rot, ts.failures);
  fmt::print(
      "  general Gauss-Newton: median {:.3f} us ({:.3f} us with condition), max error {:.3g} m / "
      "{:.3g} "
      "rad, failures {}\n",
      tg.median_us, tg.median_with_condition_us, tg.max_pos, tg.max_rot, tg.failures);
  printResult({{"poses", n},
               {"repeat", repeat},
               {"similar_median_us", fs.median_us},
               {"similar_with_condition_median_us", fs.median_with_condition_us},
               {"similar_max_position_error_m", fs.max_pos},
               {"similar_max_rotation_error_rad", fs.max_rot},
               {"similar_failures", fs.failures},
               {"general_median_us", fg.median_us},
               {"general_with_condition_median_us", fg.median_with_condition_us},
               {"general_max_position_error_m", fg.max_pos},
               {"general_max_rotation_error_rad", fg.max_rot},
               {"general_failures", fg.failures},
               {"similar_tracking_median_us", ts.median_us},
               {"similar_tracking_with_condition_median_us", ts.median_with_condition_us},
               {"similar_tracking_max_position_error_m", ts.max_pos},
               {"similar_tracking_max_rotation_error_rad", ts.max_rot},
               {"similar_tracking_failures", ts.failures},
               {"general_tracking_median_us", tg.median_us},
               {"general_tracking_with_condition_median_us", tg.median_with_condition_us},
               {"general_tracking_max_position_error_m", tg.max_pos},
               {"general_tracking_max_rotation_error_rad", tg.max_rot},
               {"general_tracking_failures", tg.failures}});
  return fs.failures + fg.failures + ts.failures + tg.failures == 0 ? 0 : 1;
}

}  // namespace

Run addFk(CLI::App& bench) {
  auto o = std::make_shared<FkOptions>();
  CLI::App* sub = bench.add_subcommand(
      "fk", "Forward kinematics speed and accuracy over a sweep of poses (general and similar)");
  sub->add_option("--geometry", o->geometry_file,
                  "Geometry with 'general' sensors; default: deploy/geometry/example.pbtxt")
      ->type_name("FILE");
  sub->add_option("--similar-geometry", o->similar_file,
                  "Geometry with 'similar' sensors; default: deploy/geometry/paper_similar.pbtxt")
      ->type_name("FILE");
  sub->add_option("--poses", o->n, "Poses in the sweep")
      ->capture_default_str()
      ->check(CLI::Range(10, 100000000));
  sub->add_option("--repeat", o->repeat, "Timing repeats (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  return [o] { return runFk(*o); };
}

}  // namespace hexapod::bench
