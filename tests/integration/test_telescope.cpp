// The telescope end to end (issue 17): the whole system in lockstep on domain 210, the
// simulator paced to the wall clock (lockstep_max_speed 1, as a TCS stream on the wall clock
// needs), `hexapodctl telescope play` publishing a short slew (90 -> 84 deg, 2 deg/s, 1 deg/s^2):
// the simulated payload's gravity follows it, the controller reports the live elevation (then holds
// it when the stream stops), the platform holds its pose through the slew; then the planner's
// compensation switched on (nothing moves until the next demand, then the status shows the model's
// offset) and an exposure while the telescope moves (the applied offset does not change at all).
#include "tcs_helpers.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hexapod {

using Catch::Matchers::Contains;
using test::hexapodctl;

namespace {

constexpr int kDomain = 210;
constexpr double kDeg = M_PI / 180;

// The deployed table (deploy/services/trajectory_planner.pbtxt) at the reference temperature.
double modelY(double e) { return 40e-6 - 30e-6 * e + 4e-6 * e * e; }
double modelZ(double e) { return -15e-6 + 10e-6 * e; }
double modelRx(double e) { return 20e-6 - 12e-6 * e; }

std::string controllerText(const test::System& sys) {
  const auto h = sys.monitor->health();
  const auto it = h.find("controller");
  return it == h.end() ? std::string() : it->second.text().to_string();
}

}  // namespace

TEST_CASE("telescope: a slew file played, gravity and feed-forward follow, compensation, exposure",
          "[integration][telescope]") {
  test::System sys(kDomain, dds::ClockMode::Lockstep, "telescope");
  sys.overrideConfig("hexapod_sim", "lockstep_max_speed", "1");
  sys.start();
  REQUIRE(sys.ready());
  REQUIRE(sys.enableAndWaitForForce());
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // settled on its hold
  const auto hold = sys.monitor->setpoint();
  REQUIRE(hold);
  const Pose target = test::toPose(hold->pose());

  // Every simulator step: the plant's elevation and the true pose.
  std::mutex m;
  std::vector<double> elevation;
  std::vector<Pose> poses;
  std::atomic<bool> recording{false};
  auto truths =
      sys.node->reader<msg::SimTruth>(dds::topic::kSimTruth, dds::qos::kLoop,
                                      [&](const msg::SimTruth& t, const dds::fdds::SampleInfo&) {
                                        if (!recording) return;
                                        std::lock_guard<std::mutex> l(m);
                                        elevation.push_back(t.elevation_rad());
                                        poses.push_back(test::toPose(t.pose()));
                                      });
  test::StatusWatch status(*sys.node);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery of the readers

  // 90 -> 84 deg from 1.5 s: 1 deg/s^2 to 2 deg/s, 1 s at 2 deg/s, braking at 1 deg/s^2 (5 s),
  // keyframes every 0.25 s; held 1 s. The first 1.5 s at the zenith: the probe readings come
  // with the first TelescopeState and the estimator's correction starts there (a step of the
  // probes' calibration error, <= ~0.3 um with 0.1 K probes), settled before the slew.
  const std::string slew = sys.options.log_dir + "/slew.csv";
  {
    std::ofstream f(slew);
    f << "# 90 -> 84 deg at 2 deg/s, 1 deg/s^2\nt_s, el_deg, structure_K\n0, 90, 293.15\n";
    for (int k = 0; k <= 20; ++k) {
      const double s = 0.25 * k;
      const double d = s < 2 ? 0.5 * s * s : s < 3 ? 2 + 2 * (s - 2) : 6 - 0.5 * (5 - s) * (5 - s);
      f << fmt::format("{:g}, {:.9g}, 293.15\n", 1.5 + s, 90 - d);
    }
    f << "7.5, 84, 293.15\n";
  }
  Pose before = target;  // the true pose just before the slew
  recording = true;
  test::CtlResult play;
  std::atomic<bool> played{false};
  std::thread player([&] {
    play = hexapodctl(kDomain, "telescope play --clock sim " + slew);
    played = true;
  });
  bool saw_live = false;
  while (!saw_live && !played) {  // the controller says so while the stream runs
    saw_live = controllerText(sys).find("live (TelescopeState)") != std::string::npos;
    if (!saw_live) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  player.join();
  recording = false;
  INFO(play.out);
  REQUIRE(play.code == 0);
  CHECK_THAT(play.out, Contains("samples sent"));
  CHECK(saw_live);
  {
    std::lock_guard<std::mutex> l(m);
    REQUIRE(elevation.size() > 1000);
    // The pose held just before the slew (the correction's step settled) is the reference.
    std::size_t start = 0;
    while (start + 1 < elevation.size() && elevation[start + 1] >= 90 * kDeg - 1e-9) ++start;
    REQUIRE(start > 500);  // >= 0.5 s of the hold recorded
    before = poses[start];
    const double calibration = difference(before, target).head<3>().norm();
    double worst_m = 0, worst_rad = 0;
    std::size_t worst_at = start;
    for (std::size_t i = start; i < poses.size(); ++i) {
      const Vector6d d = difference(poses[i], before);
      if (d.head<3>().norm() > worst_m) worst_at = i;
      worst_m = std::max(worst_m, d.head<3>().norm());
      worst_rad = std::max(worst_rad, d.tail<3>().norm());
    }
    WARN("worst at step " << worst_at - start << " of the slew, elevation "
                          << elevation[worst_at] / kDeg << " deg");
    const double lowest = *std::min_element(elevation.begin(), elevation.end());
    WARN("slew 90 -> 84 deg over " << poses.size() - start << " steps: pose error max "
                                   << worst_m * 1e9 << " nm, " << worst_rad * 1e9
                                   << " nrad; the probes' calibration step at the start "
                                   << calibration * 1e9 << " nm");
    CHECK(calibration < 0.5e-6);
    // The simulated payload's gravity followed the stream.
    CHECK(elevation.front() == Approx(90 * kDeg).margin(1e-6));
    CHECK(elevation.back() == Approx(84 * kDeg).margin(1e-6));
    CHECK(lowest == Approx(84 * kDeg).margin(3e-4));  // the extrapolation's overshoot
    // Held through the slew. The 0.1 um / 0.1 urad is the one-process figure
    // (hexapod-bench precision; tests/unit/services/test_telescope_loop.cpp: ~3 nm). Here the
    // simulator and the controller stamp each sample at its arrival in two processes, a step
    // or two apart: at 2 deg/s one step is 35 urad of elevation, a few N of
    // feed-forward, ~0.1 um of transient (measured 103-113 nm; docs/telescope.md).
    CHECK(worst_m < 3e-7);
    CHECK(worst_rad < 1e-7);
  }
  // The stream stopped: the controller holds the last elevation and says so.
  REQUIRE(dds::Monitor::waitUntil(
      [&] { return controllerText(sys).find("held (TelescopeState stale") != std::string::npos; },
      std::chrono::seconds(5)));
  CHECK_THAT(controllerText(sys), Contains("elevation 84.00 deg held"));
  auto last = status.latest();
  REQUIRE(last);
  CHECK(last->telescope_received());
  CHECK(last->telescope_elevation_rad() == Approx(84 * kDeg).margin(1e-9));

  // Compensation on: nothing moves until the next demand (the first TelescopeState came while
  // the hexapod held: zero held).
  CHECK(last->compensation_configured());
  CHECK_FALSE(last->compensation_enabled());
  {
    const auto r = hexapodctl(kDomain, "compensation on");
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Contains("completed"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  last = status.latest();
  REQUIRE(last);
  CHECK(last->compensation_enabled());
  CHECK(last->compensation_frozen());
  CHECK(last->compensation().translation_m()[1] == 0.0);
  {
    const auto r = test::hexapodctlEnabled(kDomain, "home");  // the next demand
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto s = status.latest();
        return s && !s->compensation_frozen() && !s->compensation_catching_up();
      },
      std::chrono::seconds(10)));
  last = status.latest();
  const double e84 = 84 * kDeg;
  CHECK(last->compensation().translation_m()[1] == Approx(modelY(e84)).margin(1e-12));
  CHECK(last->compensation().translation_m()[2] == Approx(modelZ(e84)).margin(1e-12));
  CHECK(last->compensation().rotation_rad()[0] == Approx(modelRx(e84)).margin(1e-12));
  // The platform went there: the setpoint moved by the offset, the true pose with it (less the
  // probes' constant calibration offset measured before the slew).
  const auto sp = sys.monitor->setpoint();
  REQUIRE(sp);
  const Vector6d moved = difference(test::toPose(sp->pose()), target);
  CHECK(moved.head<3>().norm() > 1e-6);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto t = sys.monitor->truth();
        return t && (difference(test::toPose(t->pose()), before) - moved).head<3>().norm() < 1e-7;
      },
      std::chrono::seconds(5)));

  // An exposure while the telescope moves 84 -> 80 deg: the applied offset stays exactly as it
  // was while exposing; after it, caught up to the model at 80 deg.
  const std::string expose = sys.options.log_dir + "/expose.csv";
  std::ofstream(expose) << "t_s, el_deg, exposing\n0, 84, 0\n0.5, 84, 1\n2.5, 80, 1\n"
                           "3.0, 80, 0\n3.5, 80, 0\n";
  std::size_t first = 0;
  {
    std::lock_guard<std::mutex> l(status.m);
    first = status.seen.size();
  }
  const auto r = hexapodctl(kDomain, "telescope play --clock sim " + expose);
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto s = status.latest();
        return s && !s->exposing() && !s->compensation_frozen() && !s->compensation_catching_up();
      },
      std::chrono::seconds(10)));
  {
    std::lock_guard<std::mutex> l(status.m);
    int exposing = 0, changes = 0;
    double lowest = 90 * kDeg;
    const msg::HexapodStatus* held = nullptr;
    for (std::size_t i = first; i < status.seen.size(); ++i) {
      const auto& s = status.seen[i];
      if (!s.exposing()) continue;
      ++exposing;
      lowest = std::min(lowest, s.telescope_elevation_rad());
      if (held && !(s.compensation() == held->compensation())) ++changes;
      held = &s;
    }
    WARN("exposure: " << exposing << " status samples while exposing, " << changes
                      << " with a changed compensation");
    CHECK(exposing > 10);
    CHECK(lowest < 81 * kDeg);  // the telescope did move during the exposure
    CHECK(changes == 0);
  }
  last = status.latest();
  CHECK(last->compensation().translation_m()[1] == Approx(modelY(80 * kDeg)).margin(1e-12));
}

}  // namespace hexapod
