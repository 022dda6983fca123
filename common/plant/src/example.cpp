#include "hexapod/plant/example.hpp"

#include <cmath>

namespace hexapod::plant::example {

namespace {

Eigen::Vector3d onCircle(double radius, double deg) {
  const double a = deg * M_PI / 180.0;
  return Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0);
}

LegSet ring(double rb, const double (&base_deg)[6], double rp, const double (&plat_deg)[6]) {
  LegSet l;
  for (int n = 0; n < 6; ++n) {
    l.base[n] = onCircle(rb, base_deg[n]);
    l.platform[n] = onCircle(rp, plat_deg[n]);
  }
  return l;
}

}  // namespace

LegSet actuators() {
  return ring(1.2, {-15, 15, 105, 135, 225, 255}, 0.9, {-45, 45, 75, 165, 195, 285});
}

LegSet sensors() {
  return ring(1.05, {40, 80, 160, 200, 280, 320}, 0.75, {100, 20, 220, 140, 340, 260});
}

Payload payload() {
  Payload p;
  p.mass = 5000;
  p.com_platform = Eigen::Vector3d(0, 0, 0.5);
  p.inertia_com = Eigen::Vector3d(1667, 1667, 2500).asDiagonal();
  return p;
}

Pose home() {
  Pose p;
  p.position = Eigen::Vector3d(0, 0, 1.0);
  return p;
}

Eigen::Vector3d pivot() { return Eigen::Vector3d(0, 0, 0.5); }

}  // namespace hexapod::plant::example
