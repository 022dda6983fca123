// Tracking interpolation: a smooth sky-like stream at 20 Hz interpolated at 1 kHz against the
// analytic path, extrapolation of late samples within its bound, the timeout, and refused
// samples that change nothing.
#include "hexapod/trajectory/tracker.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod;
using namespace hexapod::trajectory;
using Catch::Matchers::Contains;

namespace {

constexpr double kDeg = M_PI / 180;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Slow sinusoids and a drift, as a mirror correction while tracking a star: mm and tenths of
// a degree over minutes.
Vec6 sky(double t) {
  const double w = 2 * M_PI;
  Vec6 v;
  v << 5e-3 * std::sin(w * t / 120), 3e-3 * std::cos(w * t / 90),
      1e-3 * std::sin(w * t / 200 + 0.3), 0.5 * kDeg * std::sin(w * t / 100),
      0.3 * kDeg * std::cos(w * t / 150), 2e-5 * t + 0.1 * kDeg * std::sin(w * t / 80);
  return v;
}

Vec6 skyVelocity(double t) {
  const double w = 2 * M_PI;
  Vec6 v;
  v << 5e-3 * w / 120 * std::cos(w * t / 120), -3e-3 * w / 90 * std::sin(w * t / 90),
      1e-3 * w / 200 * std::cos(w * t / 200 + 0.3), 0.5 * kDeg * w / 100 * std::cos(w * t / 100),
      -0.3 * kDeg * w / 150 * std::sin(w * t / 150),
      2e-5 + 0.1 * kDeg * w / 80 * std::cos(w * t / 80);
  return v;
}

UserPose userOf(const Vec6& v) {
  UserPose u;
  u.translation = v.head<3>();
  u.rotation = v.tail<3>();
  return u;
}

Vec6 vecOf(const UserPose& u) {
  Vec6 v;
  v << u.translation, u.rotation;
  return v;
}

struct Errors {
  double translation = 0, rotation = 0, velocity = 0;
};

// Streams the path at 20 Hz, each sample arriving `lead` s before its time, and compares
// at(t) at 1 kHz from t0 to t1.
Errors stream(double lead, double t0, double t1) {
  TrackInterpolator tr;
  Errors e;
  int next = 0;
  for (int i = 0; t0 + i * 1e-3 <= t1; ++i) {
    const double t = t0 + i * 1e-3;
    while (next * 0.05 - lead <= t + 1e-12) {
      REQUIRE(tr.push(next * 0.05, userOf(sky(next * 0.05)), t) == "");
      ++next;
    }
    const TrackPoint p = tr.at(t);
    REQUIRE(p.status == TrackPoint::Status::Interpolated);
    const Vec6 d = vecOf(p.pose) - sky(t);
    e.translation = std::max(e.translation, d.head<3>().norm());
    e.rotation = std::max(e.rotation, d.tail<3>().norm());
    e.velocity = std::max(e.velocity, (p.velocity - skyVelocity(t)).norm());
  }
  return e;
}

}  // namespace

TEST_CASE(
    "Tracking: a 20 Hz sky-like stream at 1 kHz matches the analytic path to 0.1 um / 0.1 urad",
    "[trajectory][tracker]") {
  SECTION("samples arrive ahead of their time") {
    const Errors e = stream(0.1, 0.05, 60);
    INFO("max error " << e.translation * 1e9 << " nm, " << e.rotation * 1e9 << " nrad, velocity "
                      << e.velocity);
    CHECK(e.translation < 1e-7);
    CHECK(e.rotation < 1e-7);
    // Cubic, not linear: straight lines between the samples would be ~4 nm and ~0.4 um/s off.
    CHECK(e.translation < 1e-9);
    CHECK(e.velocity < 1e-8);
  }
  SECTION("samples arrive one period ahead: t is in the newest interval, one-sided tangent") {
    const Errors e = stream(0.05, 0.05, 60);
    INFO("max error " << e.translation * 1e9 << " nm, " << e.rotation * 1e9 << " nrad");
    CHECK(e.translation < 1e-7);
    CHECK(e.rotation < 1e-7);
  }
}

TEST_CASE("Tracking: a late stream is extrapolated within the bound, held, then lost",
          "[trajectory][tracker]") {
  TrackConfig c;
  c.max_extrapolation = 0.1;
  c.timeout = 0.5;
  TrackInterpolator tr(c);
  for (int i = 0; i <= 100; ++i) REQUIRE(tr.push(i * 0.05, userOf(sky(i * 0.05)), i * 0.05) == "");
  const double t_last = 5.0;
  CHECK(tr.lastTime() == Approx(t_last));
  const TrackPoint at_last = tr.at(t_last);
  CHECK(at_last.status == TrackPoint::Status::Interpolated);
  for (double late : {0.01, 0.05, 0.1}) {
    const TrackPoint p = tr.at(t_last + late);
    CHECK(p.status == TrackPoint::Status::Extrapolated);
    // Straight on with the last velocity: within a second-order term of the true path.
    CHECK((vecOf(p.pose) - vecOf(at_last.pose) - at_last.velocity * late).norm() < 1e-15);
    CHECK((vecOf(p.pose) - sky(t_last + late)).head<3>().norm() < 1e-7);
    CHECK((p.velocity - at_last.velocity).norm() == 0);
  }
  // Past the bound: held where the extrapolation stopped, not moving further.
  const TrackPoint edge = tr.at(t_last + 0.1);
  for (double late : {0.2, 0.4, 0.5}) {
    const TrackPoint p = tr.at(t_last + late);
    CHECK(p.status == TrackPoint::Status::Extrapolated);
    CHECK((vecOf(p.pose) - vecOf(edge.pose)).norm() == 0);
    CHECK(p.velocity.norm() == 0);
  }
  CHECK(tr.at(t_last + 0.51).status == TrackPoint::Status::Lost);
  CHECK(tr.at(t_last + 100).status == TrackPoint::Status::Lost);
  CHECK(tr.at(NAN).status == TrackPoint::Status::Lost);
}

TEST_CASE("Tracking: before the stream and with one sample", "[trajectory][tracker]") {
  TrackInterpolator tr;
  CHECK(tr.empty());
  CHECK(tr.at(0).status == TrackPoint::Status::NotStarted);
  REQUIRE(tr.push(1.0, userOf(sky(1.0)), 0.5) == "");
  CHECK(tr.at(0.9).status == TrackPoint::Status::NotStarted);
  const TrackPoint one = tr.at(1.05);
  CHECK(one.status == TrackPoint::Status::Extrapolated);
  CHECK((vecOf(one.pose) - sky(1.0)).norm() == 0);
  CHECK(one.velocity.norm() == 0);
  tr.clear();
  CHECK(tr.empty());
}

TEST_CASE("Tracking: refused samples say why and change nothing", "[trajectory][tracker]") {
  TrackConfig c;
  c.max_lead = 10;
  c.max_samples = 8;
  c.timeout = 0.1;
  TrackInterpolator tr(c);
  for (int i = 0; i < 5; ++i) REQUIRE(tr.push(i * 0.05, userOf(sky(i * 0.05)), 0.1) == "");
  auto snapshot = [&] {
    std::vector<double> v{tr.firstTime(), tr.lastTime()};
    for (double t = 0; t <= 0.6; t += 0.01) {
      const TrackPoint p = tr.at(t);
      v.push_back(static_cast<double>(p.status));
      for (int i = 0; i < 6; ++i) v.push_back(vecOf(p.pose)(i));
      for (int i = 0; i < 6; ++i) v.push_back(p.velocity(i));
    }
    return v;
  };
  const auto before = snapshot();
  UserPose nan_pose = userOf(sky(0.25));
  nan_pose.rotation.y() = NAN;
  CHECK_THAT(tr.push(0.25, nan_pose, 0.1), Contains("not finite"));
  CHECK_THAT(tr.push(NAN, userOf(sky(0.25)), 0.1), Contains("not finite"));
  CHECK_THAT(tr.push(0.2, userOf(sky(0.2)), 0.1), Contains("not after the previous"));
  CHECK_THAT(tr.push(0.15, userOf(sky(0.15)), 0.1), Contains("not after the previous"));
  CHECK_THAT(tr.push(0.25, userOf(sky(0.25)), 0.4), Contains("stale"));
  CHECK_THAT(tr.push(20.0, userOf(sky(20.0)), 0.1), Contains("ahead"));
  CHECK(snapshot() == before);
  // A full buffer refuses rather than dropping samples still needed.
  for (int i = 5; i < 8; ++i) REQUIRE(tr.push(i * 0.05, userOf(sky(i * 0.05)), 0.1) == "");
  const auto full = snapshot();
  CHECK_THAT(tr.push(0.4, userOf(sky(0.4)), 0.1), Contains("too many samples"));
  CHECK(snapshot() == full);
  // Once time has moved on, old samples make room again.
  CHECK(tr.push(0.4, userOf(sky(0.4)), 0.45) == "");
  CHECK(tr.firstTime() == Approx(0.25));
}

TEST_CASE("Tracking: angles stay continuous across +-pi", "[trajectory][tracker]") {
  TrackInterpolator tr;
  UserPose a, b;
  a.rotation.z() = M_PI - 0.01;
  b.rotation.z() = -M_PI + 0.01;
  REQUIRE(tr.push(0, a, 0) == "");
  REQUIRE(tr.push(1, b, 0) == "");
  const TrackPoint mid = tr.at(0.5);
  CHECK(std::abs(std::remainder(mid.pose.rotation.z() - M_PI, 2 * M_PI)) < 1e-12);
  CHECK(mid.velocity(5) == Approx(0.02));
}

TEST_CASE("Tracking: invalid configuration is refused", "[trajectory][tracker]") {
  TrackConfig c;
  c.timeout = 0.05;  // below max_extrapolation
  CHECK_THROWS_AS(TrackInterpolator(c), std::invalid_argument);
  c = TrackConfig{};
  c.max_lead = NAN;
  CHECK_THROWS_AS(TrackInterpolator(c), std::invalid_argument);
  c = TrackConfig{};
  c.max_samples = 2;
  CHECK_THROWS_AS(TrackInterpolator(c), std::invalid_argument);
}
