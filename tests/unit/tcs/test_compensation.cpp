// tcs::Compensation (issue 17): the look-up compensation as data, frozen while exposing,
// caught up without a step, switched without moving.
#include "hexapod/tcs/compensation.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hexapod;

namespace {

tcs::CompensationParams params() {
  tcs::CompensationParams p;
  p.axes[1].elevation = {40e-6, -30e-6, 4e-6, 0, 0};
  p.axes[2].elevation = {-15e-6, 10e-6, 0, 0, 0};
  p.axes[2].temperature = {0, 3e-6, 0.05e-6, 0, 0};
  p.catch_up_time = 2.0;
  return p;
}

constexpr double kDt = 1e-3;

}  // namespace

TEST_CASE("compensation: the polynomials in elevation and temperature", "[tcs][precision]") {
  const tcs::Compensation c(params());
  const double e = 0.7, T = 293.15 - 4;
  const Vector6d m = c.model(e, T);
  CHECK(m(0) == 0);
  CHECK(m(1) == Approx(40e-6 - 30e-6 * e + 4e-6 * e * e));
  CHECK(m(2) == Approx(-15e-6 + 10e-6 * e + 3e-6 * -4 + 0.05e-6 * 16));
  CHECK(m.tail<3>().norm() == 0);
}

TEST_CASE("compensation: frozen while exposing, then caught up smoothly", "[tcs][precision]") {
  tcs::Compensation c(params());
  double e = 0.5;
  double t = 0;
  Vector6d prev = c.update(t, e, 293.15, false);
  CHECK((prev - c.model(e, 293.15)).norm() < 1e-15);
  double max_step = 0;
  int changes_exposing = 0;
  for (int k = 1; k < 20000; ++k) {
    t = k * kDt;
    e = 0.5 + 0.02 * t;  // the telescope moves ~1 deg/s
    const bool exposing = t >= 3 && t < 8;
    const Vector6d a = c.update(t, e, 293.15, exposing);
    if (exposing && (a - prev).norm() != 0) ++changes_exposing;
    if (exposing) CHECK(c.frozen());
    max_step = std::max(max_step, (a - prev).norm());
    if (t > 8 + 2.0 + 1e-6) {
      CHECK(!c.catchingUp());
      CHECK((a - c.model(e, 293.15)).norm() < 1e-15);
    }
    if (t > 8.5 && t < 9.5) CHECK(c.catchingUp());
    prev = a;
  }
  CHECK(changes_exposing == 0);
  // The model moves ~0.5 nm per ms here; the catch-up of ~3 um over 2 s may not step: its
  // largest per-cycle change stays within ~1.5 x (distance / catch-up time) x dt + the model's.
  CHECK(max_step < 1.5 * 3.5e-6 / 2.0 * kDt + 1e-9);
}

TEST_CASE("compensation: a switch holds the offset until the next demand", "[tcs][precision]") {
  tcs::Compensation c(params());
  const double e = 0.4;
  Vector6d a = c.update(0, e, 293.15, false);
  const Vector6d on = a;
  CHECK(on.norm() > 1e-6);
  c.setEnabled(false);
  for (int k = 1; k <= 1000; ++k) {
    a = c.update(k * kDt, e, 293.15, false);
    CHECK(a == on);  // nothing moves
  }
  CHECK(c.frozen());
  c.demand();
  Vector6d prev = a;
  double max_step = 0;
  for (int k = 1001; k <= 4000; ++k) {
    a = c.update(k * kDt, e, 293.15, false);
    max_step = std::max(max_step, (a - prev).norm());
    prev = a;
  }
  CHECK(a.norm() < 1e-15);  // blended to zero
  CHECK(max_step < 1.5 * on.norm() / 2.0 * kDt);
  c.setEnabled(true);
  a = c.update(4.001, e, 293.15, false);
  CHECK(a.norm() < 1e-15);  // still off until a demand
  c.demand();
  for (int k = 4002; k <= 7000; ++k) a = c.update(k * kDt, e, 293.15, false);
  CHECK((a - on).norm() < 1e-15);
}

TEST_CASE("compensation parameters are validated", "[tcs][precision]") {
  tcs::CompensationParams p = params();
  p.axes[4].elevation[2] = NAN;
  CHECK_THROWS_WITH(tcs::Compensation(p), Catch::Contains("ry"));
  p = params();
  p.axes[0].temperature[0] = 1e-6;
  CHECK_THROWS_WITH(tcs::Compensation(p), Catch::Contains("temperature[0]"));
  p = params();
  p.catch_up_time = 0;
  CHECK_THROWS_WITH(tcs::Compensation(p), Catch::Contains("catch_up_time"));
}
