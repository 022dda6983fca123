#include "hexapod/control/estimator.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hexapod::control {

void validate(const EstimatorParams& p) {
  if (!(p.max_residual > 0) || !std::isfinite(p.max_residual))
    throw std::invalid_argument("EstimatorParams.max_residual (m) must be finite and > 0");
  if (!(p.max_condition > 1) || !std::isfinite(p.max_condition))
    throw std::invalid_argument("EstimatorParams.max_condition must be finite and > 1");
  if (!(p.max_position_uncertainty >= 0) || !std::isfinite(p.max_position_uncertainty))
    throw std::invalid_argument("EstimatorParams.max_position_uncertainty (m) must be >= 0");
  if (!(p.sensor_noise >= 0) || !std::isfinite(p.sensor_noise))
    throw std::invalid_argument("EstimatorParams.sensor_noise (m) must be >= 0");
}

PoseEstimator::PoseEstimator(const EstimatorParams& p)
    : params_((validate(p), p)), fk_(p.sensors, p.workspace) {}

const PoseEstimate& PoseEstimator::estimate(const Vector6d& lengths, const std::array<int, 6>& status) {
  PoseEstimate& o = out_;
  o.valid = false;
  o.source = EstimateSource::None;
  o.residual = 0;
  o.condition = 0;
  o.reason[0] = '\0';
  for (int n = 0; n < 6; ++n) {
    if (status[static_cast<std::size_t>(n)] != 0) {
      std::snprintf(o.reason, sizeof o.reason, "sensor channel %d status %d", n + 1,
                    status[static_cast<std::size_t>(n)]);
      return o;  // keep the prior: a dropped channel does not make the last pose wrong
    }
  }
  if (!lengths.allFinite()) {
    std::snprintf(o.reason, sizeof o.reason, "sensor lengths not finite");
    return o;
  }
  const bool tracked = prior_.has_value();
  const FkResult r = fk_.solve(lengths, prior_);
  if (!r.ok()) {
    std::snprintf(o.reason, sizeof o.reason, "forward kinematics: %.90s", r.error.c_str());
    prior_.reset();
    return o;
  }
  const FkSolution& s = r.solutions[static_cast<std::size_t>(r.selected)];
  o.pose = s.pose;
  o.residual = s.residual;
  o.condition = r.condition;
  o.source = tracked ? EstimateSource::Tracked : EstimateSource::Global;
  if (!(s.residual <= params_.max_residual)) {
    std::snprintf(o.reason, sizeof o.reason, "residual %.3g m > max %.3g m", s.residual, params_.max_residual);
    prior_.reset();
    return o;
  }
  prior_ = s.pose;
  if (!(r.condition <= params_.max_condition)) {
    // The pose is right, but the layout cannot resolve it well enough to control on.
    std::snprintf(o.reason, sizeof o.reason,
                  "sensor layout ill-conditioned here: cond %.3g > max %.3g (cannot meet accuracy)",
                  r.condition, params_.max_condition);
    return o;
  }
  if (params_.max_position_uncertainty > 0) {
    // sigma_pose ~ noise * ||J^-1|| (largest singular value of the inverse)
    const Matrix6d J = lengthJacobian(params_.sensors.legs, s.pose);
    const Eigen::JacobiSVD<Matrix6d> svd(J);
    const double smin = svd.singularValues()(5);
    const double u = smin > 0 ? params_.sensor_noise / smin : INFINITY;
    if (!(u <= params_.max_position_uncertainty)) {
      std::snprintf(o.reason, sizeof o.reason, "pose uncertainty %.3g m > required %.3g m (sensor layout)", u,
                    params_.max_position_uncertainty);
      return o;
    }
  }
  o.valid = true;
  return o;
}

}  // namespace hexapod::control
