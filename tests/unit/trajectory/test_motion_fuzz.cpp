// Random input to every piece the planner calls with data from the wire: nothing crashes or
// hangs, every answer is finite, and what is refused is refused with std::invalid_argument
// or a reason string. Fixed seeds: a failure is reproducible.
#include "hexapod/trajectory/motion.hpp"
#include "hexapod/trajectory/tracker.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using namespace hexapod;
using namespace hexapod::trajectory;

namespace {

struct Fuzz {
  std::mt19937_64 rng{12345};
  // Mostly ordinary magnitudes, sometimes extreme or non-finite ones.
  double value(double scale) {
    const int pick = std::uniform_int_distribution<int>(0, 19)(rng);
    const double u = std::uniform_real_distribution<double>(-1, 1)(rng);
    if (pick == 0) return std::numeric_limits<double>::quiet_NaN();
    if (pick == 1) return u > 0 ? INFINITY : -INFINITY;
    if (pick == 2) return u * 1e300;
    if (pick == 3) return u * 1e-300;
    if (pick == 4) return 0;
    return u * scale;
  }
  Eigen::Vector3d vec(double scale) { return {value(scale), value(scale), value(scale)}; }
  Pose pose() {
    Pose p;
    p.position = Eigen::Vector3d(0, 0, 1) + vec(0.05);
    p.rotation = fromFixedXYZ({value(0.1), value(0.1), value(0.1)});
    return p;
  }
  MoveLimits limits() {
    auto pos = [&](double s) { return std::abs(value(s)) + (value(1) > 0 ? s : 0); };
    return {{pos(0.005), pos(0.01), pos(0.05)}, {pos(0.005), pos(0.01), pos(0.05)}};
  }
};

bool finite(const PoseSample& s) {
  return s.pose.position.allFinite() && s.pose.rotation.coeffs().allFinite() &&
         s.velocity.allFinite() && s.acceleration.allFinite();
}

// Samples a motion at a few times, including absurd ones; everything must be finite.
void probe(const Motion& m, Fuzz& f) {
  REQUIRE(std::isfinite(m.duration()));
  for (double t : {0.0, m.duration() / 3, m.duration(), -1.0, 1e300, f.value(10)})
    CHECK(finite(m.sample(t)));
}

}  // namespace

TEST_CASE("Fuzz: ScalarStop, makeMove, makeStop and makeBlend on random input",
          "[trajectory][fuzz]") {
  Fuzz f;
  int built = 0, refused = 0;
  for (int i = 0; i < 400; ++i) {
    const MoveLimits lim = f.limits();
    try {
      const ScalarStop s(f.value(0.01), f.value(0.02), lim.translation);
      CHECK(std::isfinite(s.duration()));
      CHECK(std::isfinite(s.sample(s.duration() / 2).position));
      ++built;
    } catch (const std::invalid_argument&) {
      ++refused;
    }
    const Pose a = f.pose(), b = f.pose();
    const Eigen::Vector3d pivot = f.vec(0.5);
    std::shared_ptr<const Motion> move;
    try {
      move = makeMove(a, b, pivot, lim);
      probe(*move, f);
      ++built;
    } catch (const std::invalid_argument&) {
      ++refused;
    }
    try {
      PoseSample now;
      now.pose = a;
      now.velocity << f.vec(0.005), f.vec(0.005);
      now.acceleration << f.vec(0.01), f.vec(0.01);
      const auto stop = makeStop(now, pivot, lim);
      probe(*stop, f);
      ++built;
    } catch (const std::invalid_argument&) {
      ++refused;
    }
    if (move && std::isfinite(move->duration()) && move->duration() < 1e4) {
      try {
        const auto blend = makeBlend(move, f.value(move->duration()), f.pose(), pivot, lim);
        probe(*blend, f);
        ++built;
      } catch (const std::invalid_argument&) {
        ++refused;
      }
    }
  }
  // Both outcomes occur: the fuzzing reaches the planning code, not only the input checks.
  CHECK(built > 200);
  CHECK(refused > 50);
}

TEST_CASE("Fuzz: TrackInterpolator on random samples", "[trajectory][fuzz]") {
  Fuzz f;
  TrackInterpolator tr;
  int accepted = 0, refused = 0;
  double now = 0;
  for (int i = 0; i < 5000; ++i) {
    now += std::abs(f.value(0.05));
    if (!std::isfinite(now) || now > 1e6) now = i * 0.05;
    UserPose u;
    u.translation = f.vec(0.01);
    u.rotation = f.vec(0.01);
    const double t = now + f.value(0.3);
    const std::string why = tr.push(t, u, now);
    (why.empty() ? accepted : refused)++;
    const TrackPoint p = tr.at(now + f.value(0.2));
    CHECK(p.pose.finite());
    CHECK(p.velocity.allFinite());
    CHECK(p.acceleration.allFinite());
  }
  CHECK(accepted > 500);
  CHECK(refused > 500);
}
