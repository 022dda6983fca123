#include "hexapod/kinematics/pose.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod {
namespace {

Eigen::Quaterniond expMap(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

// Rotation vector of q; q is taken with w >= 0 so the angle is in [0, pi].
Eigen::Vector3d logMap(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-300) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

}  // namespace

Pose Pose::canonical() const {
  Pose p = *this;
  p.rotation.normalize();
  if (p.rotation.w() < 0) p.rotation.coeffs() = -p.rotation.coeffs();
  return p;
}

Pose retract(const Pose& pose, const Vector6d& delta) {
  Pose out;
  out.position = pose.position + delta.head<3>();
  out.rotation = (expMap(delta.tail<3>()) * pose.rotation).normalized();
  return out;
}

Vector6d difference(const Pose& a, const Pose& b) {
  Vector6d d;
  d.head<3>() = a.position - b.position;
  d.tail<3>() = logMap(a.rotation * b.rotation.conjugate());
  return d;
}

double rotationDistance(const Pose& a, const Pose& b) {
  return logMap(a.rotation * b.rotation.conjugate()).norm();
}

Eigen::Quaterniond fromEulerXZY(const EulerXZY& e) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return Eigen::Quaterniond(AngleAxisd(e.psi, Vector3d::UnitY()) *
                            AngleAxisd(e.theta, Vector3d::UnitZ()) *
                            AngleAxisd(e.phi, Vector3d::UnitX()));
}

EulerXZY toEulerXZY(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  EulerXZY e;
  const double s = std::clamp(R(1, 0), -1.0, 1.0);
  e.theta = std::asin(s);
  if (std::abs(s) > 1.0 - 1e-12) {  // gimbal lock: phi and psi share one axis
    e.phi = 0;
    e.psi = std::atan2(R(0, 2), R(2, 2));
  } else {
    e.phi = std::atan2(-R(1, 2), R(1, 1));
    e.psi = std::atan2(-R(2, 0), R(0, 0));
  }
  return e;
}

Eigen::Quaterniond fromFixedXYZ(const FixedXYZ& r) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return Eigen::Quaterniond(AngleAxisd(r.rz, Vector3d::UnitZ()) *
                            AngleAxisd(r.ry, Vector3d::UnitY()) *
                            AngleAxisd(r.rx, Vector3d::UnitX()));
}

FixedXYZ toFixedXYZ(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  FixedXYZ r;
  const double s = std::clamp(-R(2, 0), -1.0, 1.0);
  r.ry = std::asin(s);
  if (std::abs(s) > 1.0 - 1e-12) {  // gimbal lock: rx and rz share one axis
    r.rx = 0;
    r.rz = std::atan2(-R(0, 1), R(1, 1));
  } else {
    r.rx = std::atan2(R(2, 1), R(2, 2));
    r.rz = std::atan2(R(1, 0), R(0, 0));
  }
  return r;
}

Pose rotateAboutPivot(const Pose& pose, const Eigen::Quaterniond& q_rot,
                      const Eigen::Vector3d& pivot_platform) {
  const Eigen::Vector3d pivot_base = pose.toBase(pivot_platform);
  Pose out;
  out.rotation = (q_rot * pose.rotation).normalized();
  out.position = pivot_base - out.rotation * pivot_platform;
  return out;
}

Pose poseFromPivotMotion(const Pose& home, const Eigen::Vector3d& pivot_platform,
                         const Eigen::Vector3d& translation, const Eigen::Quaterniond& q_rot) {
  Pose out = rotateAboutPivot(home, q_rot, pivot_platform);
  out.position += translation;
  return out;
}

}  // namespace hexapod
