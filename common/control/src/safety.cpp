#include "hexapod/control/safety.hpp"

namespace hexapod::control {

const char* toString(ControllerState s) noexcept {
  switch (s) {
    case ControllerState::Disabled:
      return "Disabled";
    case ControllerState::Enabled:
      return "Enabled";
    case ControllerState::Fault:
      return "Fault";
  }
  return "?";
}

const char* toString(FaultCode f) noexcept {
  switch (f) {
    case FaultCode::None:
      return "None";
    case FaultCode::Commanded:
      return "Commanded";
    case FaultCode::StaleSensors:
      return "StaleSensors";
    case FaultCode::StaleSetpoint:
      return "StaleSetpoint";
    case FaultCode::SensorStatus:
      return "SensorStatus";
    case FaultCode::InvalidPose:
      return "InvalidPose";
    case FaultCode::NonFiniteInput:
      return "NonFiniteInput";
    case FaultCode::IllConditioned:
      return "IllConditioned";
    case FaultCode::FollowingError:
      return "FollowingError";
    case FaultCode::NonFiniteOutput:
      return "NonFiniteOutput";
    case FaultCode::ActuatorFault:
      return "ActuatorFault";
    case FaultCode::OwnStall:
      return "OwnStall";
  }
  return "?";
}

}  // namespace hexapod::control
