#pragma once
// Leg geometries: which joints connect base and platform. Pure data plus checks.
#include "hexapod/kinematics/types.hpp"

#include <optional>

namespace hexapod {

/// Six legs: base joints in the base frame, platform joints in the platform frame (m).
struct LegSet {
  Points6 base;
  Points6 platform;
};

enum class SensorLayout {
  Similar,  ///< the paper's: planar, platform joint n = mu * base joint n (z = 0 both)
  General,  ///< any six sensor lines with 3-D joints
};

/// The sensor hexapod. For Similar, legs.platform is mu * legs.base (kept filled so that
/// code needing only the legs does not care about the layout).
struct SensorGeometry {
  SensorLayout layout = SensorLayout::General;
  double mu = 0;  ///< Similar only: platform/base scale factor
  LegSet legs;
};

/// Builds a Similar geometry from six planar base joints (x, y) and mu. Does not validate.
SensorGeometry makeSimilarGeometry(double mu, const std::array<Eigen::Vector2d, 6>& base_xy);
/// Builds a General geometry. Does not validate.
SensorGeometry makeGeneralGeometry(const LegSet& legs);

/// Basic checks shared by every leg set: finite coordinates, no two joints of one frame
/// closer than min_separation (m). Throws GeometryError naming the legs and the distance.
void checkLegSet(const LegSet& legs, const std::string& what, double min_separation = 1e-6);

}  // namespace hexapod
