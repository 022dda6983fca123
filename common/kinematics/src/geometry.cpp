#include "hexapod/kinematics/geometry.hpp"

#include <sstream>

namespace hexapod {

SensorGeometry makeSimilarGeometry(double mu, const std::array<Eigen::Vector2d, 6>& base_xy) {
  SensorGeometry g;
  g.layout = SensorLayout::Similar;
  g.mu = mu;
  for (int n = 0; n < 6; ++n) {
    g.legs.base[n] = Eigen::Vector3d(base_xy[n].x(), base_xy[n].y(), 0.0);
    g.legs.platform[n] = mu * g.legs.base[n];
  }
  return g;
}

SensorGeometry makeGeneralGeometry(const LegSet& legs) {
  SensorGeometry g;
  g.layout = SensorLayout::General;
  g.legs = legs;
  return g;
}

void checkLegSet(const LegSet& legs, const std::string& what, double min_separation) {
  for (int n = 0; n < 6; ++n) {
    if (!legs.base[n].allFinite() || !legs.platform[n].allFinite()) {
      throw GeometryError(what + ": joint coordinates of leg " + std::to_string(n + 1) +
                          " are not finite");
    }
  }
  auto check = [&](const Points6& pts, const char* frame) {
    for (int i = 0; i < 6; ++i) {
      for (int j = i + 1; j < 6; ++j) {
        const double d = (pts[i] - pts[j]).norm();
        if (d < min_separation) {
          std::ostringstream os;
          os << what << ": " << frame << " joints of legs " << i + 1 << " and " << j + 1
             << " coincide (distance " << d << " m < " << min_separation << " m)";
          throw GeometryError(os.str());
        }
      }
    }
  };
  check(legs.base, "base");
  check(legs.platform, "platform");
}

}  // namespace hexapod
