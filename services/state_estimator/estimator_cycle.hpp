#pragma once
// state_estimator's per-sample logic without DDS: one SensorLengths sample in,
// control::PoseEstimator's decision, the sensor cross-check against the latest actuator
// feedback (control::SensorCrossCheck), one PlatformState and the Health status out. No
// allocation per sample (tests/unit/services/test_cycle_allocations.cpp): the message's reason
// is a bounded string, which fastddsgen 2.3 generates as a fixed-size fixed_string.
#include "hexapod/control/estimator.hpp"
#include "hexapod/control/loop_checks.hpp"
#include "hexapod/control/sensor_cross_check.hpp"
#include "hexapod/dds/health_status.hpp"

#include <hexapod/idl/ActuatorFeedback.h>
#include <hexapod/idl/PlatformState.h>
#include <hexapod/idl/SensorLengths.h>

#include <optional>

namespace hexapod::services {

/// control::PoseEstimator on the wire types: one sample in, one state out.
void toPlatformState(const msg::SensorLengths& in, const control::PoseEstimate& e,
                     msg::PlatformState& out);

/// The feedback's motor positions, drive forces and brake, with the sample they were read at.
control::DriveSample toDriveSample(const msg::ActuatorFeedback& fb) noexcept;

class EstimatorCycle {
 public:
  /// Validates (throws). `checks`: the sensors' range and the stream rule every sample must
  /// pass (null: the stream rule only).
  /// Without `check` the cross-check is off (Health says so).
  explicit EstimatorCycle(const control::EstimatorParams& p,
                          const control::LengthLimits* checks = nullptr,
                          const std::optional<control::CrossCheckParams>& check = std::nullopt);
  /// Before onSample: a sample that arrived at `arrival_ns` (steady clock) from `writer`.
  /// Refused (older than the last, the same sequence with other lengths, a second writer, a
  /// channel with status OK not finite or outside the range): counted, not solved, nothing
  /// published (the controller's 4 ms state timeout brakes if no good sample follows).
  bool accept(const msg::SensorLengths& in, std::int64_t arrival_ns, std::uint64_t writer = 0);
  std::uint64_t refused() const noexcept { return checker_.refused(); }
  const control::Verdict& lastRefusal() const noexcept { return checker_.lastRefusal(); }
  /// Rewrites the refusal text of Health ("refused N sensor samples; last: ...") and returns
  /// it; the service calls it at most once a second.
  const char* reportRefusals() noexcept;
  /// `feedback`: the latest ActuatorFeedback (nullptr: none yet); a repeat is ignored. The
  /// cross-check runs on the sample the feedback's positions belong to (the one before this,
  /// in the loop's order) and a trip makes this sample's pose invalid.
  msg::PlatformState& onSample(const msg::SensorLengths& in,
                               const msg::ActuatorFeedback* feedback = nullptr);
  const control::PoseEstimate& estimate() const noexcept { return estimator_.last(); }
  /// Off: the samples' temperatures are ignored (no thermal correction). On (default): each
  /// sample with temperatures_measured is corrected for its bar and mount temperatures
  /// (control::PoseEstimator::setTemperatures, coefficients from EstimatorParams::thermal)
  /// before FK, and the PlatformState carries the corrected lengths; a sample without them
  /// is solved uncorrected.
  void setThermalCorrection(bool on) noexcept { thermal_correction_ = on; }
  /// The last sample was thermally corrected.
  bool correcting() const noexcept { return estimator_.correcting(); }
  /// Null when the cross-check is off by configuration.
  const control::CrossCheckResult* crossCheck() const noexcept {
    return check_ ? &check_->result() : nullptr;
  }
  /// The last sample was invalid for another reason than the one before it (worth a log line).
  bool reasonChanged() const noexcept { return reason_changed_; }
  /// The text of the last sample's reason (the estimator's or the cross-check's).
  const char* reason() const noexcept;
  dds::HealthStatus health() const noexcept;

 private:
  control::PoseEstimator estimator_;
  control::LengthChecker checker_;
  std::optional<control::SensorCrossCheck> check_;
  msg::PlatformState out_;
  control::PoseEstimate last_;  // only its reason fields
  int last_check_channel_ = 0;
  bool refused_ = false;  // the last sample: valid by the estimator, refused by the check
  bool reason_changed_ = false;
  bool thermal_correction_ = true;
  char refusal_text_[160] = {};
};

}  // namespace hexapod::services
