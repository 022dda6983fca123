#pragma once
// The design model (leg sets with their limits, home, pivot) of a loaded geometry file: what
// the path check and hexapod-design's analyses both check poses against.
#include "hexapod/design/model.hpp"
#include "hexapod/kinematics/hexapod_geometry.hpp"

namespace hexapod::trajectory {

design::DesignModel designModelOf(const HexapodGeometry& g);

}  // namespace hexapod::trajectory
