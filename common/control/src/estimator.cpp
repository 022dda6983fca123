#include "hexapod/control/estimator.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/SVD>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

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
  try {
    validate(p.thermal);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("EstimatorParams.thermal: ") + e.what());
  }
}

namespace {
/// Formats into a fixed buffer, cut at its size (no allocation), always terminated.
template <std::size_t N, class... A>
void format(char (&buf)[N], fmt::format_string<A...> f, A&&... a) {
  const auto r = fmt::format_to_n(buf, N - 1, f, std::forward<A>(a)...);
  *r.out = '\0';
}
}  // namespace

PoseEstimator::PoseEstimator(const EstimatorParams& p)
    : params_((validate(p), p)), fk_(p.sensors, p.workspace) {}

void PoseEstimator::setReason(EstimateReason code, int channel, int status, FkError fk) {
  PoseEstimate& o = out_;
  if (code == o.reason_code && channel == o.channel && status == o.channel_status &&
      fk == o.fk_error)
    return;
  o.reason_code = code;
  o.channel = channel;
  o.channel_status = status;
  o.fk_error = fk;
  // Only here, at a change of reason: the text never carries per-sample figures.
  switch (code) {
    case EstimateReason::None:
      o.reason[0] = '\0';
      break;
    case EstimateReason::ChannelBad:
      format(o.reason, "sensor channel {} status {}", channel, status);
      break;
    case EstimateReason::LengthsNotFinite:
      format(o.reason, "sensor lengths not finite");
      break;
    case EstimateReason::ForwardKinematics:
      format(o.reason, "forward kinematics: {:.90}", toString(fk));
      break;
    case EstimateReason::Residual:
      format(o.reason, "residual > max {:.3g} m (residual_m has the figure)", params_.max_residual);
      break;
    case EstimateReason::IllConditioned:
      format(o.reason,
             "sensor layout ill-conditioned here: cond > max {:.3g} (cannot meet accuracy)",
             params_.max_condition);
      break;
    case EstimateReason::Uncertainty:
      format(o.reason, "pose uncertainty > required {:.3g} m (sensor layout)",
             params_.max_position_uncertainty);
      break;
  }
}

void PoseEstimator::setTemperatures(const Vector6d& bars, double structure) noexcept {
  have_temperatures_ = bars.allFinite() && std::isfinite(structure);
  bar_temperatures_ = bars;
  structure_temperature_ = structure;
}

const PoseEstimate& PoseEstimator::estimate(const Vector6d& measured,
                                            const std::array<int, 6>& status) {
  PoseEstimate& o = out_;
  o.valid = false;
  o.source = EstimateSource::None;
  o.residual = 0;
  o.condition = 0;
  o.uncertainty = 0;
  for (int n = 0; n < 6; ++n) {
    if (status[static_cast<std::size_t>(n)] != 0) {
      setReason(EstimateReason::ChannelBad, n + 1, status[static_cast<std::size_t>(n)]);
      return o;  // keep the prior: a dropped channel does not make the last pose wrong
    }
  }
  if (!measured.allFinite()) {
    setReason(EstimateReason::LengthsNotFinite);
    return o;
  }
  corrected_ = measured;
  if (have_temperatures_)
    correctSensorLengths(params_.thermal, params_.sensors.legs,
                         prior_ ? *prior_ : params_.workspace.home, bar_temperatures_,
                         structure_temperature_, corrected_);
  const Vector6d& lengths = corrected_;
  const bool tracked = prior_.has_value();
  FkResult r = fk_.solve(lengths, prior_);
  if (have_temperatures_ && !tracked && r.ok()) {
    // Global solve: the mounts' term was linearised about home; once more about the pose.
    const Pose first = r.solutions[static_cast<std::size_t>(r.selected)].pose;
    corrected_ = measured;
    correctSensorLengths(params_.thermal, params_.sensors.legs, first, bar_temperatures_,
                         structure_temperature_, corrected_);
    r = fk_.solve(lengths, first);
  }
  if (!r.ok()) {
    setReason(EstimateReason::ForwardKinematics, 0, 0, r.error);
    prior_.reset();
    return o;
  }
  const FkSolution& s = r.solutions[static_cast<std::size_t>(r.selected)];
  o.pose = s.pose;
  o.residual = s.residual;
  o.condition = r.condition;
  o.source = tracked ? EstimateSource::Tracked : EstimateSource::Global;
  if (!(s.residual <= params_.max_residual)) {
    setReason(EstimateReason::Residual);
    prior_.reset();
    return o;
  }
  prior_ = s.pose;
  // FK gives bounds from one LU: cond_2 <= condition <= 6 cond_2 and ||J^-1||_2 <= inverse_norm
  // <= sqrt(6) ||J^-1||_2. Where the bound alone cannot decide (between limit and 6x or
  // sqrt(6)x the limit) the SVD is taken, so the decision is the SVD's, as before; on the
  // crossed layout (cond_2 ~2-3.5, limit 50) it is never needed.
  std::optional<Eigen::JacobiSVD<Matrix6d>> svd;
  auto exact = [&]() -> const Eigen::Vector<double, 6>& {
    if (!svd) svd.emplace(lengthJacobian(params_.sensors.legs, s.pose));
    return svd->singularValues();
  };
  if (!(o.condition <= params_.max_condition) && o.condition <= 6.0 * params_.max_condition) {
    const auto& sv = exact();
    // At the pose only: the similar layout's midpoint term (FkResult::condition) matters within
    // ~1e-6 x scale of its singular set, where the pose's own figure is ~1e7, far above 6x.
    o.condition = sv(5) > 0 ? sv(0) / sv(5) : INFINITY;
  }
  if (!(o.condition <= params_.max_condition)) {
    // The pose is right, but the layout cannot resolve it well enough to control on.
    setReason(EstimateReason::IllConditioned);
    return o;
  }
  if (params_.max_position_uncertainty > 0) {
    // sigma_pose ~ noise * ||J^-1||_2 (largest singular value of the inverse)
    double u = params_.sensor_noise * r.inverse_norm;
    if (!(u <= params_.max_position_uncertainty) &&
        u <= std::sqrt(6.0) * params_.max_position_uncertainty) {
      const double smin = exact()(5);
      u = smin > 0 ? params_.sensor_noise / smin : INFINITY;
    }
    o.uncertainty = u;
    if (!(u <= params_.max_position_uncertainty)) {
      setReason(EstimateReason::Uncertainty);
      return o;
    }
  }
  setReason(EstimateReason::None);
  o.valid = true;
  return o;
}

}  // namespace hexapod::control
