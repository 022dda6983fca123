#pragma once
// Actuator health without DDS: does each drive deliver the force it was told to? The drive's
// current (force) loop is modelled as a first-order lag of time constant tau: after a cycle T
// with demand d held, the expected force is d + (f - d) exp(-T / tau). A status that differs
// from that by more than the tolerance (docs/faults.md, "Actuator health") names a dead,
// partial or stuck drive; the driver's saturated flag names a saturated one. While the brakes
// are on (demanded or reported) nothing is judged: a braked drive may be de-energised; the
// model is re-seeded from the first status after the release. No allocation.
#include "hexapod/io/actuator_types.hpp"

#include <array>
#include <cstdint>

namespace hexapod::io {

struct ActuatorHealthParams {
  double period_s = 1e-3;               ///< s, the drive's (hardware) cycle
  double servo_time_constant_s = 3e-4;  ///< s, the current loop's lag (the plant's)
  double force_floor_n = 300;           ///< N, absolute part of the tolerance
  double force_relative = 0.05;         ///< fraction of |expected| added to the tolerance
};
/// Throws std::invalid_argument naming the field.
void validate(const ActuatorHealthParams& p);

/// What is wrong with the actuators (ActuatorFeedback.fault_code, Health.error_code).
enum class ActuatorFaultCode : std::uint32_t {
  None = 0,
  ForceMismatch = 1,   ///< applied force differs from the lagged demand (dead, partial, stuck)
  Saturated = 2,       ///< the drive reports saturation
  DriveSilent = 3,     ///< the drive's status stopped updating
  Stalled = 4,         ///< actuator_io itself did not run for longer than stall_fault_s
  DriveRestarted = 5,  ///< the drive's cycle went back (the hardware or simulator restarted)
  StartedEnabled = 6,  ///< actuator_io (re)started while the controller was enabled
};
const char* toString(ActuatorFaultCode c) noexcept;

/// Channel index for a fault that is not one actuator's (silent drive, own stall).
inline constexpr std::uint32_t kAllActuators = 6;

struct ActuatorVerdict {
  ActuatorFaultCode code = ActuatorFaultCode::None;
  std::uint32_t channel = kAllActuators;  ///< 0..5, or kAllActuators
  double expected_n = 0, applied_n = 0;   ///< N, for the message
};

class ActuatorHealth {
 public:
  explicit ActuatorHealth(const ActuatorHealthParams& p);  ///< validates (throws)
  /// The demand just written: it acts from the drive's next cycle on.
  void demanded(const ActuatorDemand& d) noexcept;
  /// Judges a status (once per new status cycle; a repeated cycle is not judged again).
  ActuatorVerdict check(const ActuatorStatus& s) noexcept;
  /// N, the tolerance on channel n for the current expectation.
  double tolerance(int n) const noexcept;
  const std::array<double, 6>& expected() const noexcept { return expected_; }
  /// Forget the expectation (re-seeded from the next unbraked status).
  void reset() noexcept { seeded_ = false; }

 private:
  ActuatorHealthParams p_;
  double decay_;  // exp(-T / tau)
  std::array<double, 6> expected_{}, demand_{}, previous_{};
  bool demand_brake_ = true;
  bool seeded_ = false;
  std::uint64_t cycle_ = 0;
};

}  // namespace hexapod::io
