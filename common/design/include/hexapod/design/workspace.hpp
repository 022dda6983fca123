#pragma once
// Workspace envelope slices (design paper figures 4 and 5): the boundary of the reachable
// translations (no rotation) in a plane through home, limited by strokes, joint angles and
// leg clearance (Feasibility), found per ray of a polar grid by a coarse march and bisection.
#include "hexapod/design/feasibility.hpp"

#include <functional>

namespace hexapod::design {

enum class SlicePlane {
  XZ,  ///< translations (x, 0, z) from home: the paper's Figure 4 (Y = 0)
  XY,  ///< translations (x, y, offset) from home: Figure 5 (Z = offset from home)
};

struct SliceOptions {
  SlicePlane plane = SlicePlane::XZ;
  double offset = 0;        ///< XY: z offset from home, m (XZ: y offset, normally 0)
  int rays = 360;           ///< polar grid: ray directions, equally spaced
  double max_radius = 1.0;  ///< m, searched up to here
  int march_steps = 200;    ///< coarse samples per ray before bisection
  double tolerance = 1e-6;  ///< m, bisection stops here
  /// Called after each ray with (rays done, rays total); may be empty.
  std::function<void(int, int)> progress;
};

struct SlicePoint {
  double angle = 0;      ///< rad, in the slice plane from its first axis (x) towards the second
  double radius = 0;     ///< m, the last feasible distance from the centre
  double u = 0, v = 0;   ///< m, boundary point: (x, z) or (x, y) offsets from home
  bool limited = false;  ///< false: still feasible at max_radius
  Violation limit;       ///< what stops the ray (when limited)
};

struct Slice {
  SliceOptions options;
  bool centre_feasible = true;  ///< false: the slice centre itself violates `centre_limit`
  Violation centre_limit;
  std::vector<SlicePoint> points;
};

/// The envelope in one plane. The feasible set along each ray is taken to be an interval
/// starting at the centre (the first violation found by the march is bracketed and bisected).
Slice workspaceSlice(const Feasibility& feasibility, const SliceOptions& options);

}  // namespace hexapod::design
