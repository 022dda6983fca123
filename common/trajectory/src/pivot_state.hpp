#pragma once
// Motions are planned in pivot coordinates (the pivot point's position and the rotation about
// it) but sampled as the platform origin's PoseSample (what the controller takes). These two
// helpers convert between them: P = c - R p, so P' = c' - w x Rp and
// P'' = c'' - w' x Rp - w x (w x Rp).
#include "hexapod/trajectory/move.hpp"

namespace hexapod::trajectory::detail {

struct PivotState {
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), dc = Eigen::Vector3d::Zero(),
                  ddc = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();  // base frame
};

inline PivotState pivotState(const PoseSample& s, const Eigen::Vector3d& pivot) {
  PivotState p;
  p.q = s.pose.rotation.normalized();
  const Eigen::Vector3d rp = p.q * pivot;
  p.w = s.velocity.tail<3>();
  p.dw = s.acceleration.tail<3>();
  p.c = s.pose.position + rp;
  p.dc = s.velocity.head<3>() + p.w.cross(rp);
  p.ddc = s.acceleration.head<3>() + p.dw.cross(rp) + p.w.cross(p.w.cross(rp));
  return p;
}

inline PoseSample poseSample(const PivotState& p, const Eigen::Vector3d& pivot) {
  PoseSample s;
  s.pose.rotation = p.q.normalized();
  const Eigen::Vector3d rp = s.pose.rotation * pivot;
  s.pose.position = p.c - rp;
  s.velocity.head<3>() = p.dc - p.w.cross(rp);
  s.velocity.tail<3>() = p.w;
  s.acceleration.head<3>() = p.ddc - p.dw.cross(rp) - p.w.cross(p.w.cross(rp));
  s.acceleration.tail<3>() = p.dw;
  return s;
}

inline Eigen::Quaterniond expMap(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace hexapod::trajectory::detail
