// Leg clearance and workspace envelope slices (design paper section 3.2, figures 4 and 5).
#include "example_model.hpp"
#include "hexapod/design/workspace.hpp"

#include <catch2/catch.hpp>

using namespace hexapod;
using Eigen::Vector3d;

TEST_CASE("segment distance", "[design][clearance]") {
  using design::segmentDistance;
  // Crossing segments at a known offset.
  CHECK(segmentDistance(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(0, -1, 0.3),
                        Vector3d(0, 1, 0.3)) == Approx(0.3));
  // Intersecting.
  CHECK(segmentDistance(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(0, -1, 0),
                        Vector3d(0, 1, 0)) == Approx(0).margin(1e-15));
  // Parallel, overlapping and not.
  CHECK(segmentDistance(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0.5, 0.2, 0),
                        Vector3d(2, 0.2, 0)) == Approx(0.2));
  CHECK(segmentDistance(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 0, 0),
                        Vector3d(3, 0, 0)) == Approx(1));
  // Closest points at end points.
  CHECK(segmentDistance(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 1, 0),
                        Vector3d(2, 2, 0)) == Approx(std::sqrt(2.0)));
  // Degenerate (points).
  CHECK(segmentDistance(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(0, 3, 4),
                        Vector3d(0, 3, 4)) == Approx(5));
  // Against brute force on random segments.
  std::srand(7);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int k = 0; k < 200; ++k) {
    const Vector3d a(rnd(), rnd(), rnd()), b(rnd(), rnd(), rnd()), c(rnd(), rnd(), rnd()),
        d(rnd(), rnd(), rnd());
    double best = 1e9;
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        best = std::min(best, ((a + (b - a) * i / 200.0) - (c + (d - c) * j / 200.0)).norm());
      }
    }
    const double s = segmentDistance(a, b, c, d);
    CHECK(s <= best + 1e-12);
    CHECK(s >= best - 2e-2);
  }
}

TEST_CASE("feasibility: home is feasible, limits are found and described", "[design][clearance]") {
  const design::Feasibility f(test::exampleModel());
  CHECK_FALSE(f.check(f.model().home).has_value());
  // The crossed sensor pairs meet at home: excluded, with a warning each.
  CHECK(f.warnings().size() >= 3);
  Pose up = f.model().home;
  up.position.z() += 0.3;  // actuators 1.1745 + ~0.26 > max
  const auto v = f.check(up);
  REQUIRE(v.has_value());
  CHECK(v->kind == design::LimitKind::StrokeMax);
  CHECK(v->describe().find("length") != std::string::npos);
}

TEST_CASE("XY slice at home height has the hexapod's 3-fold symmetry", "[design][workspace]") {
  const design::Feasibility f(test::exampleModel());
  design::SliceOptions o;
  o.plane = design::SlicePlane::XY;
  o.rays = 72;
  int calls = 0;
  o.progress = [&](int done, int total) {
    ++calls;
    CHECK(done <= total);
  };
  const design::Slice s = design::workspaceSlice(f, o);
  CHECK(calls == 72);
  REQUIRE(s.points.size() == 72);
  CHECK(s.centre_feasible);
  for (int k = 0; k < 72; ++k) {
    const auto& p = s.points[k];
    CHECK(p.limited);
    CHECK(p.radius > 0.05);
    CHECK(p.radius == Approx(s.points[(k + 24) % 72].radius).margin(1e-5));  // +120 deg
    // Just inside is feasible, just outside is not.
    Pose in = f.model().home;
    in.position += Vector3d(p.u, p.v, 0);
    CHECK_FALSE(f.check(in).has_value());
    Pose out = f.model().home;
    out.position += Vector3d(std::cos(p.angle), std::sin(p.angle), 0) * (p.radius + 1e-5);
    CHECK(f.check(out).has_value());
  }
}

TEST_CASE("XZ slice: infeasible centre gives an empty slice with the reason",
          "[design][workspace]") {
  const design::Feasibility f(test::exampleModel());
  design::SliceOptions o;
  o.plane = design::SlicePlane::XY;
  o.offset = 0.5;  // far above the actuator strokes
  o.rays = 8;
  const design::Slice s = design::workspaceSlice(f, o);
  CHECK_FALSE(s.centre_feasible);
  for (const auto& p : s.points) CHECK(p.radius == 0);
  o.plane = design::SlicePlane::XZ;
  o.offset = 0;
  const design::Slice xz = design::workspaceSlice(f, o);
  CHECK(xz.centre_feasible);
  for (const auto& p : xz.points) CHECK(p.radius > 0.05);
}

TEST_CASE("thick legs: leg-to-leg clearance limits the envelope",
          "[design][workspace][clearance]") {
  design::DesignModel m = test::exampleModel();
  // Sensors thick enough to come within 5 mm of the nearest actuator at home.
  double dmin = 1e9;
  const LegSet& a = m.actuators.legs;
  const LegSet& se = m.sensors.legs;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      dmin = std::min(dmin, design::segmentDistance(a.base[i], m.home.toBase(a.platform[i]),
                                                    se.base[j], m.home.toBase(se.platform[j])));
    }
  }
  m.sensors.leg_diameter = 2 * (dmin - 0.005) - m.actuators.leg_diameter;
  const design::Feasibility f(m);
  CHECK_FALSE(f.check(m.home).has_value());
  CHECK(f.clearanceMargin(m.home) > 0);
  design::SliceOptions o;
  o.plane = design::SlicePlane::XY;
  o.rays = 36;
  const design::Slice s = design::workspaceSlice(f, o);
  int clearance = 0;
  for (const auto& p : s.points) {
    if (p.limit.kind != design::LimitKind::Clearance) continue;
    ++clearance;
    Pose at = m.home;
    at.position += Vector3d(p.u, p.v, 0);
    CHECK(f.clearanceMargin(at) >= -1e-9);
    CHECK(f.clearanceMargin(at) < 1e-5);  // the boundary is where the legs touch
  }
  CHECK(clearance > 0);
}
