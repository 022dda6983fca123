#include "hexapod/design/feasibility.hpp"

#include "hexapod/design/joint_angles.hpp"
#include "hexapod/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace hexapod::design {

double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Minimise |p0 + s d1 - (q0 + t d2)| over s, t in [0, 1].
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double tiny = 1e-300;
  double s = 0;
  double t = 0;
  if (a <= tiny && e <= tiny) return r.norm();
  if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // >= 0; 0 for parallel segments
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

const char* limitKindName(LimitKind k) {
  switch (k) {
    case LimitKind::StrokeMin:
      return "stroke_min";
    case LimitKind::StrokeMax:
      return "stroke_max";
    case LimitKind::BaseJointAngle:
      return "base_joint_angle";
    case LimitKind::PlatformJointAngle:
      return "platform_joint_angle";
    case LimitKind::Clearance:
      return "clearance";
  }
  return "?";
}

std::string Violation::describe() const {
  // At a boundary found by bisection value ~ bound: name the limit and its bound.
  std::ostringstream os;
  os.precision(6);
  os << set << ' ' << leg << ' ';
  switch (kind) {
    case LimitKind::StrokeMin:
      os << "length at min " << bound << " m";
      break;
    case LimitKind::StrokeMax:
      os << "length at max " << bound << " m";
      break;
    case LimitKind::BaseJointAngle:
      os << "base joint angle at limit " << bound * 180 / M_PI << " deg";
      break;
    case LimitKind::PlatformJointAngle:
      os << "platform joint angle at limit " << bound * 180 / M_PI << " deg";
      break;
    case LimitKind::Clearance:
      os << "clearance to " << other_set << ' ' << other_leg << " at " << bound * 1e3
         << " mm (sum of radii)";
      break;
  }
  return os.str();
}

namespace {

const LegSetModel& setOf(const DesignModel& m, int s) { return s == 0 ? m.actuators : m.sensors; }

}  // namespace

Feasibility::Feasibility(const DesignModel& model) : model_(model) {
  auto add = [&](int sa, int la, int sb, int lb) {
    pairs_.push_back(
        {sa, la, sb, lb, 0.5 * (setOf(model_, sa).leg_diameter + setOf(model_, sb).leg_diameter)});
  };
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 6; ++i) {
      for (int j = i + 1; j < 6; ++j) add(s, i, s, j);
    }
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) add(0, i, 1, j);
  }
  // Pairs already in contact at home are not motion limits of this (centre-line) model.
  const Pose& home = model_.home;
  std::vector<Pair> kept;
  for (const Pair& p : pairs_) {
    const LegSetModel& A = setOf(model_, p.set_a);
    const LegSetModel& B = setOf(model_, p.set_b);
    const double d = segmentDistance(A.legs.base[p.leg_a], home.toBase(A.legs.platform[p.leg_a]),
                                     B.legs.base[p.leg_b], home.toBase(B.legs.platform[p.leg_b]));
    if (d < p.radii) {
      std::ostringstream os;
      os << std::fixed << std::setprecision(1);
      os << A.name << ' ' << p.leg_a + 1 << " and " << B.name << ' ' << p.leg_b + 1 << " are "
         << d * 1e3 << " mm apart at home (< " << p.radii * 1e3
         << " mm, the sum of their radii): excluded from the clearance limit";
      warnings_.push_back(os.str());
    } else {
      kept.push_back(p);
    }
  }
  pairs_ = kept;
}

std::optional<Violation> Feasibility::check(const Pose& pose) const {
  for (int s = 0; s < 2; ++s) {
    const LegSetModel& set = setOf(model_, s);
    const Eigen::Matrix<double, 3, 6> L = legVectors(set.legs, pose);
    const Eigen::Matrix3d Rt = pose.R().transpose();
    for (int n = 0; n < 6; ++n) {
      const double len = L.col(n).norm();
      Violation v;
      v.set = set.name;
      v.leg = n + 1;
      v.value = len;
      if (len < set.min_length) {
        v.kind = LimitKind::StrokeMin;
        v.bound = set.min_length;
        return v;
      }
      if (len > set.max_length) {
        v.kind = LimitKind::StrokeMax;
        v.bound = set.max_length;
        return v;
      }
      const double ab = vectorAngle(L.col(n), set.base_axes[n]);
      if (ab > set.max_base_joint_angle) {
        v.kind = LimitKind::BaseJointAngle;
        v.value = ab;
        v.bound = set.max_base_joint_angle;
        return v;
      }
      const double ap = vectorAngle(Rt * L.col(n), set.platform_axes[n]);
      if (ap > set.max_platform_joint_angle) {
        v.kind = LimitKind::PlatformJointAngle;
        v.value = ap;
        v.bound = set.max_platform_joint_angle;
        return v;
      }
    }
  }
  for (const Pair& p : pairs_) {
    const LegSetModel& A = setOf(model_, p.set_a);
    const LegSetModel& B = setOf(model_, p.set_b);
    const double d = segmentDistance(A.legs.base[p.leg_a], pose.toBase(A.legs.platform[p.leg_a]),
                                     B.legs.base[p.leg_b], pose.toBase(B.legs.platform[p.leg_b]));
    if (d < p.radii) {
      Violation v;
      v.kind = LimitKind::Clearance;
      v.set = A.name;
      v.leg = p.leg_a + 1;
      v.other_set = B.name;
      v.other_leg = p.leg_b + 1;
      v.value = d;
      v.bound = p.radii;
      return v;
    }
  }
  return std::nullopt;
}

double Feasibility::clearanceMargin(const Pose& pose) const {
  double margin = std::numeric_limits<double>::infinity();
  for (const Pair& p : pairs_) {
    const LegSetModel& A = setOf(model_, p.set_a);
    const LegSetModel& B = setOf(model_, p.set_b);
    const double d = segmentDistance(A.legs.base[p.leg_a], pose.toBase(A.legs.platform[p.leg_a]),
                                     B.legs.base[p.leg_b], pose.toBase(B.legs.platform[p.leg_b]));
    margin = std::min(margin, d - p.radii);
  }
  return margin;
}

}  // namespace hexapod::design
