#include "hexapod/design/workspace.hpp"

#include <cmath>

namespace hexapod::design {

Slice workspaceSlice(const Feasibility& feasibility, const SliceOptions& options) {
  Slice slice;
  slice.options = options;
  const Pose& home = feasibility.model().home;
  const bool xz = options.plane == SlicePlane::XZ;
  auto poseAt = [&](double u, double v) {
    Pose p = home;
    p.position +=
        xz ? Eigen::Vector3d(u, options.offset, v) : Eigen::Vector3d(u, v, options.offset);
    return p;
  };
  if (auto v = feasibility.check(poseAt(0, 0))) {
    slice.centre_feasible = false;
    slice.centre_limit = *v;
  }
  const int rays = std::max(options.rays, 1);
  const int steps = std::max(options.march_steps, 1);
  for (int k = 0; k < rays; ++k) {
    SlicePoint pt;
    pt.angle = 2.0 * M_PI * k / rays;
    const double cu = std::cos(pt.angle);
    const double cv = std::sin(pt.angle);
    if (slice.centre_feasible) {
      double good = 0;
      double bad = -1;
      for (int i = 1; i <= steps; ++i) {
        const double r = options.max_radius * i / steps;
        if (auto v = feasibility.check(poseAt(r * cu, r * cv))) {
          bad = r;
          pt.limit = *v;
          break;
        }
        good = r;
      }
      if (bad > 0) {
        pt.limited = true;
        while (bad - good > options.tolerance) {
          const double mid = 0.5 * (good + bad);
          if (auto v = feasibility.check(poseAt(mid * cu, mid * cv))) {
            bad = mid;
            pt.limit = *v;
          } else {
            good = mid;
          }
        }
      }
      pt.radius = good;
    } else {
      pt.limited = true;
      pt.limit = slice.centre_limit;
    }
    pt.u = pt.radius * cu;
    pt.v = pt.radius * cv;
    slice.points.push_back(pt);
    if (options.progress) options.progress(k + 1, rays);
  }
  return slice;
}

}  // namespace hexapod::design
