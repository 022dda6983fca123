#pragma once
// Lifecycle, fault codes and the actuator command shared by both control laws.
#include "hexapod/kinematics/types.hpp"

#include <cstdint>

namespace hexapod::control {

/// Disabled: brakes on, no motion commanded. Enabled: closing the loop. Fault: the safe
/// state (brakes on, integrators reset) entered on a fault; leave it with clearFault().
enum class ControllerState : std::uint8_t { Disabled = 0, Enabled = 1, Fault = 2 };

/// Why the controller is in Fault. The first reason is kept until clearFault().
enum class FaultCode : std::uint8_t {
  None = 0,
  Commanded = 1,        ///< enterSafeState() from outside (operator, supervisor)
  StaleSensors = 2,     ///< sensor sample older than sensor_timeout
  StaleSetpoint = 3,    ///< setpoint older than setpoint_timeout
  SensorStatus = 4,     ///< a sensor channel reported a bad status
  InvalidPose = 5,      ///< the pose estimate is flagged invalid
  NonFiniteInput = 6,   ///< NaN / inf in an input
  IllConditioned = 7,   ///< actuator Jacobian (wrench mapping / feed-forward) too ill-conditioned
  FollowingError = 8,   ///< |desired - measured| above max_following_error
  NonFiniteOutput = 9,  ///< the computed command was not finite
  ActuatorFault = 10,   ///< actuator_io latched a drive fault (ActuatorFeedback.fault_code)
  OwnStall = 11,        ///< the controller itself did not run for stale_fault_after (SIGSTOP,
                        ///< a host stall): what queued meanwhile only looks fresh
};

const char* toString(ControllerState s) noexcept;
const char* toString(FaultCode f) noexcept;

/// What actuator_io receives. Brake: engage the brakes (zero motion); `force` then holds the
/// gravity feed-forward of the last valid pose (or zero) so a servo still energised shares
/// the load until the brakes close. Force: apply `force` (N, + pushes the platform away from
/// the base) in current (torque) mode.
enum class ActuatorMode : std::uint8_t { Brake = 0, Force = 1 };

struct ActuatorCommand {
  Vector6d force = Vector6d::Zero();
  ActuatorMode mode = ActuatorMode::Brake;
};

/// The lifecycle both laws share. Not a controller by itself.
class Lifecycle {
 public:
  ControllerState state() const noexcept { return state_; }
  FaultCode fault() const noexcept { return fault_; }
  /// Disabled -> Enabled. False (state unchanged) from Fault: clearFault() first.
  bool enable() noexcept {
    if (state_ == ControllerState::Fault) return false;
    state_ = ControllerState::Enabled;
    return true;
  }
  /// Enabled -> Disabled; no effect in Fault (a fault is only left by clearFault()).
  void disable() noexcept {
    if (state_ == ControllerState::Enabled) state_ = ControllerState::Disabled;
  }
  /// The one way into the safe state; calling it again keeps the first reason. Returns true
  /// if this call made the transition.
  bool enterFault(FaultCode reason) noexcept {
    if (state_ == ControllerState::Fault) return false;
    state_ = ControllerState::Fault;
    fault_ = reason == FaultCode::None ? FaultCode::Commanded : reason;
    return true;
  }
  /// Fault -> Disabled (the reason is cleared). False when not in Fault.
  bool clearFault() noexcept {
    if (state_ != ControllerState::Fault) return false;
    state_ = ControllerState::Disabled;
    fault_ = FaultCode::None;
    return true;
  }

 private:
  ControllerState state_ = ControllerState::Disabled;
  FaultCode fault_ = FaultCode::None;
};

}  // namespace hexapod::control
