// Tracking through hexapodctl: a short 20 Hz CSV of a smooth sky-like path; the planner follows
// it (TRACKING) and, when the stream ends, stops under control. Lockstep: the real-time loop
// trips its (correct) stale-estimate fault under the parallel builds of this shared VM. The
// stream's wall-clock times map onto the planner clock at arrival, so the simulator is paced to
// at most real time: unpaced, a fast machine ran 0.5 s of planner time between two 50 ms samples,
// the stream timed out and the planner stopped a third of the way (a CI failure).
#include "tcs_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <thread>

namespace hexapod {

using Catch::Matchers::Contains;

TEST_CASE("hexapodctl track FILE: follows a 20 Hz stream, controlled stop at its end",
          "[integration][tcs]") {
  constexpr int kDomain = 192;
  test::System sys(kDomain, dds::ClockMode::Lockstep, "tcs-track");
  sys.overrideConfig("hexapod_sim", "lockstep_max_speed", "1");
  sys.start();
  REQUIRE(sys.ready());
  test::StatusWatch watch(*sys.node);
  {
    const auto r = test::hexapodctl(kDomain, "enable --timeout 10s");
    INFO(r.out);
    REQUIRE(r.code == 0);
  }

  // 3 s at 20 Hz: slow drift in x and a small rotation about z, as a telescope tracking
  // through a field de-rotation (mm and deg columns: the file carries its units).
  const std::string file = sys.options.log_dir + "/sky.csv";
  {
    std::ofstream f(file);
    f << "# sky-like path for the tracking test\n";
    f << "t_s,x_mm,y_mm,rz_deg\n";
    for (int k = 0; k <= 60; ++k) {
      const double t = 0.05 * k;
      f << t << "," << 0.5 * t << "," << 0.2 * std::sin(0.5 * t) << "," << 0.002 * t << "\n";
    }
  }
  const auto r = test::hexapodctlEnabled(kDomain, "track " + file + " --timeout 60s");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("61 samples sent"));
  CHECK(watch.sawState(msg::HEXAPOD_TRACKING));

  // After the stream: a controlled stop near the last sample, then at rest.
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto s = watch.latest();
        return s && s->state() == msg::HEXAPOD_ENABLED_IDLE;
      },
      std::chrono::seconds(10)));
  REQUIRE(dds::Monitor::waitUntil(
      [&] {
        const auto sp = sys.monitor->setpoint();
        return sp && !sp->in_motion();
      },
      std::chrono::seconds(10)));
  const auto s = watch.latest();
  REQUIRE(s);
  CHECK(s->commanded().translation_m()[0] == Approx(1.5e-3).margin(0.3e-3));
  CHECK(s->commanded().rotation_rad()[2] == Approx(0.006 * M_PI / 180).margin(0.002 * M_PI / 180));

  // A bad file is refused before anything is sent.
  {
    std::ofstream f(sys.options.log_dir + "/bad.csv");
    f << "t_s,x_mm\n0,0\n0.05,abc\n";
  }
  const auto bad = test::hexapodctl(kDomain, "track " + sys.options.log_dir + "/bad.csv");
  CHECK(bad.code == 2);  // usage: the file is refused before anything is sent
  CHECK_THAT(bad.out, Contains("bad.csv:3:6"));
}

}  // namespace hexapod
