#include "hexapod/kinematics/validate.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>

namespace hexapod {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double rmsRadius(const Points6& base) {
  double s = 0;
  for (const auto& b : base) s += b.head<2>().squaredNorm();
  return std::sqrt(s / 6.0);
}

}  // namespace

double similarQCondition(double mu, const Points6& base) {
  const double r = rmsRadius(base);
  if (!(r > 0) || !std::isfinite(r)) return kInf;
  Matrix6d Q;
  for (int n = 0; n < 6; ++n) {
    const double x = base[n].x() / r, y = base[n].y() / r;
    Q.row(n) << 1.0, 2 * x, 2 * y, -2 * mu * x * x, -2 * mu * x * y, -2 * mu * y * y;
  }
  if (!Q.allFinite()) return kInf;
  return conditionNumber(Q);
}

void validateSimilarGeometry(const SensorGeometry& g, double max_q_condition) {
  std::ostringstream os;
  os.precision(6);
  if (g.layout != SensorLayout::Similar)
    throw GeometryError("sensor geometry: layout is not 'similar'");
  const double mu = g.mu;
  if (!std::isfinite(mu) || mu <= 0) {
    os << "similar sensor geometry: mu = " << mu << " must be > 0";
    throw GeometryError(os.str());
  }
  if (std::abs(mu - 1.0) < 1e-3) {
    os << "similar sensor geometry: mu = " << mu
       << " is within 1e-3 of 1 (parallel sensors: the forward kinematics is singular)";
    throw GeometryError(os.str());
  }
  checkLegSet(g.legs, "similar sensor geometry");
  const double r = rmsRadius(g.legs.base);
  for (int n = 0; n < 6; ++n) {
    if (std::abs(g.legs.base[n].z()) > 1e-12 * std::max(r, 1.0)) {
      os << "similar sensor geometry: base joint " << n + 1 << " has z = " << g.legs.base[n].z()
         << " m (must be 0: planar layout)";
      throw GeometryError(os.str());
    }
    if ((g.legs.platform[n] - mu * g.legs.base[n]).norm() > 1e-12 * std::max(r, 1.0)) {
      os << "similar sensor geometry: platform joint " << n + 1 << " is not mu x base joint";
      throw GeometryError(os.str());
    }
  }
  const double c = similarQCondition(mu, g.legs.base);
  if (!(c <= max_q_condition)) {
    os << "similar sensor geometry: the six base joints lie on (or too near) one conic: "
          "cond(Q) = "
       << c << " > " << max_q_condition << " (paper eq. 14; move some joints off the curve)";
    throw GeometryError(os.str());
  }
}

void validateSensorGeometry(const SensorGeometry& g) {
  if (g.layout == SensorLayout::Similar) {
    validateSimilarGeometry(g);
  } else {
    checkLegSet(g.legs, "general sensor geometry");
  }
}

PoseNoise poseNoise(const LegSet& legs, const Pose& pose, double sensor_noise_m) {
  const double sigma = sensor_noise_m;
  PoseNoise out;
  const Matrix6d J = lengthJacobian(legs, pose);
  if (!J.allFinite()) return {kInf, kInf, kInf};
  const Eigen::JacobiSVD<Matrix6d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d& s = svd.singularValues();
  if (!(s(5) > 1e-15 * s(0))) return {kInf, kInf, kInf};
  out.condition = s(0) / s(5);
  // (J^T J)^-1 = V diag(1/s^2) V^T
  const Matrix6d& V = svd.matrixV();
  const Matrix6d cov =
      sigma * sigma * V * s.cwiseAbs2().cwiseInverse().asDiagonal() * V.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ep(cov.block<3, 3>(0, 0),
                                                          Eigen::EigenvaluesOnly);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> er(cov.block<3, 3>(3, 3),
                                                          Eigen::EigenvaluesOnly);
  out.position_noise_m = std::sqrt(std::max(ep.eigenvalues()(2), 0.0));
  out.rotation_noise_rad = std::sqrt(std::max(er.eigenvalues()(2), 0.0));
  return out;
}

std::vector<Pose> conditioningGrid(const WorkspaceBox& workspace) {
  const WorkspaceBox& ws = workspace;
  std::vector<Pose> grid;
  const Pose home = ws.home.canonical();
  auto rotated = [&](const Eigen::Vector3d& rotvec, const Eigen::Vector3d& dp) {
    Vector6d d;
    d << dp, rotvec;
    return retract(home, d);
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  grid.push_back(home);
  const double m = ws.max_rotation;
  const Eigen::Vector3d horizontal[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                        Eigen::Vector3d(1, 1, 0).normalized(),
                                        Eigen::Vector3d(1, -1, 0).normalized()};
  for (double a : {1e-3, 0.5 * m, m}) {
    for (const auto& ax : horizontal) {
      grid.push_back(rotated(a * ax, zero));
      grid.push_back(rotated(-a * ax, zero));
    }
    grid.push_back(rotated(a * Eigen::Vector3d::UnitZ(), zero));
    grid.push_back(rotated(-a * Eigen::Vector3d::UnitZ(), zero));
  }
  for (double a : {3e-3, 0.5 * m}) {
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sz = -1; sz <= 1; sz += 2) {
        grid.push_back(rotated(Eigen::Vector3d(sx * a, 0, sz * a), zero));
        grid.push_back(rotated(Eigen::Vector3d(0, sx * a, sz * a), zero));
      }
    }
  }
  const Eigen::Vector3d h = ws.translation_half_range;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Eigen::Vector3d dp(i * h.x(), j * h.y(), k * h.z());
        grid.push_back(rotated(zero, dp));
        grid.push_back(rotated(Eigen::Vector3d(0.3 * m, 0.2 * m, 0.3 * m), dp));
      }
    }
  }
  return grid;
}

Conditioning evaluateConditioning(const LegSet& legs, const std::vector<Pose>& poses,
                                  double sensor_noise_m) {
  const double sigma = sensor_noise_m;
  Conditioning c;
  c.poses = static_cast<int>(poses.size());
  bool first = true;
  for (const Pose& p : poses) {
    const PoseNoise n = poseNoise(legs, p, sigma);
    if (first || n.condition > c.worst_condition) {
      c.worst_condition = n.condition;
      c.worst_pose = p;
      first = false;
    }
    c.position_noise_m = std::max(c.position_noise_m, n.position_noise_m);
    c.rotation_noise_rad = std::max(c.rotation_noise_rad, n.rotation_noise_rad);
  }
  return c;
}

Conditioning evaluateConditioning(const LegSet& legs, const WorkspaceBox& workspace,
                                  double sensor_noise_m) {
  return evaluateConditioning(legs, conditioningGrid(workspace), sensor_noise_m);
}

}  // namespace hexapod
