#pragma once
// The state estimator's logic, without DDS: forward kinematics on one sensor sample and the
// decision whether the controller may trust the pose. A pose is valid only when every channel
// is OK, FK found one unambiguous pose, its residual and the conditioning are within limits,
// and the pose uncertainty (sensor noise x ||J^-1||) meets the required accuracy. So with the
// paper's `similar` layout at home (singular) it refuses to report a trustworthy pose, and the
// controller, which faults on an invalid pose, cannot enable there.
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/forward.hpp"

#include <optional>

namespace hexapod::control {

struct EstimatorParams {
  SensorGeometry sensors;
  WorkspaceBox workspace;               ///< of the start-up (global) solve
  double sensor_noise = 0;              ///< m, 1 sigma per reading (for the uncertainty check)
  double max_residual = 1e-6;           ///< m, max_n |L_n(pose) - measured_n|
  double max_condition = 100;           ///< cond(sensor length Jacobian)
  double max_position_uncertainty = 0;  ///< m; 0: no check
  /// Expansion coefficients of the sensor bars and mounts (geometry file `thermal`): used
  /// once measured temperatures are given (setTemperatures).
  ThermalModel thermal;
};
/// Throws std::invalid_argument naming the field.
void validate(const EstimatorParams& p);

/// Why an estimate is not valid (PoseEstimate::reason_code); text: PoseEstimate::reason.
enum class EstimateReason : std::uint8_t {
  None = 0,
  ChannelBad,  ///< channel (1-6) reports status != OK
  LengthsNotFinite,
  ForwardKinematics,  ///< FK selected nothing (PoseEstimate::fk_error)
  Residual,           ///< residual > max_residual
  IllConditioned,     ///< cond_2(J) > max_condition
  Uncertainty,        ///< sensor_noise ||J^-1||_2 > max_position_uncertainty
};

/// Same values and order as msg::EstimateSource (idl/PlatformState.idl).
enum class EstimateSource : std::uint8_t { None = 0, Tracked = 1, Global = 2 };

struct PoseEstimate {
  Pose pose;           ///< meaningful when source != None
  bool valid = false;  ///< the controller may close the loop on `pose`
  EstimateSource source = EstimateSource::None;
  double residual = 0;  ///< m
  /// Upper bound on cond_2(sensor length Jacobian): ||J||_F ||J^-1||_F (at most 6x the SVD
  /// figure, FkResult::condition), replaced by the exact SVD figure when the bound alone
  /// cannot decide against max_condition; so `condition <= max_condition` means exactly
  /// cond_2 <= max_condition, as before. 0 when not computed.
  double condition = 0;
  double uncertainty =
      0;  ///< m, bound on sensor_noise ||J^-1||_2 (exact when near the limit); 0: not checked
  EstimateReason reason_code = EstimateReason::None;
  int channel = 0;                   ///< ChannelBad: the first bad channel (1-6)
  int channel_status = 0;            ///< ChannelBad: its status
  FkError fk_error = FkError::None;  ///< ForwardKinematics: why
  /// Text of reason_code (+ channel, FK error and limits; the per-sample figures are the fields
  /// above). Rewritten only when the reason changes, never per sample. Empty when valid.
  char reason[120] = "";
};

class PoseEstimator {
 public:
  explicit PoseEstimator(const EstimatorParams& p);  ///< validates; geometry errors throw
  /// One sample. `channel_status[n]` 0 = OK (any other value: the channel is bad and is
  /// named in the reason). Tracks from the previous trusted pose; without one (start-up,
  /// after a failure) a global solve.
  const PoseEstimate& estimate(const Vector6d& lengths, const std::array<int, 6>& channel_status);
  bool hasPrior() const noexcept { return prior_.has_value(); }
  /// Measured temperatures (K) of the six sensor bars and of the structure (the sensor
  /// mounts): from now on each reading is corrected for them before FK
  /// (hexapod::correctSensorLengths). Non-finite values: the correction stops.
  void setTemperatures(const Vector6d& bars, double structure) noexcept;
  void clearTemperatures() noexcept { have_temperatures_ = false; }
  bool correcting() const noexcept { return have_temperatures_; }
  /// The last sample's lengths as FK used them (thermally corrected when correcting()): what
  /// the nominal geometry shows; the decoupled law closes its loop on these.
  const Vector6d& correctedLengths() const noexcept { return corrected_; }
  const PoseEstimate& last() const noexcept { return out_; }

 private:
  void setReason(EstimateReason code, int channel = 0, int status = 0, FkError fk = FkError::None);

  EstimatorParams params_;
  ForwardKinematics fk_;
  std::optional<Pose> prior_;
  PoseEstimate out_;
  bool have_temperatures_ = false;
  Vector6d corrected_ = Vector6d::Zero();
  Vector6d bar_temperatures_ = Vector6d::Zero();
  double structure_temperature_ = 0;
};

}  // namespace hexapod::control
