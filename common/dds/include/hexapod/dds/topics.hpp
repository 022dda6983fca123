#pragma once
// Topic names and the generated type behind each. One place, so every service, tool and test
// agrees. QoS profile names (deploy/qos/*.xml) are "<kind>.writer" / "<kind>.reader".
#include <hexapod/idl/ActuatorCommandPubSubTypes.h>
#include <hexapod/idl/ActuatorFeedbackPubSubTypes.h>
#include <hexapod/idl/CommandAckPubSubTypes.h>
#include <hexapod/idl/HealthPubSubTypes.h>
#include <hexapod/idl/HexapodCommandPubSubTypes.h>
#include <hexapod/idl/HexapodStatusPubSubTypes.h>
#include <hexapod/idl/PlatformStatePubSubTypes.h>
#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <hexapod/idl/SetpointPubSubTypes.h>
#include <hexapod/idl/SimPubSubTypes.h>
#include <hexapod/idl/TelescopeStatePubSubTypes.h>
#include <hexapod/idl/TrackTargetPubSubTypes.h>

#include <array>
#include <string>
#include <string_view>

namespace hexapod::dds {

/// Maps a generated sample type to its PubSubType (type support).
template <class T>
struct TypeSupportOf;

#define HEXAPOD_DDS_TYPE(T)                   \
  template <>                                 \
  struct TypeSupportOf<hexapod::msg::T> {     \
    using type = hexapod::msg::T##PubSubType; \
  };
HEXAPOD_DDS_TYPE(SensorLengths)
HEXAPOD_DDS_TYPE(PlatformState)
HEXAPOD_DDS_TYPE(Setpoint)
HEXAPOD_DDS_TYPE(ActuatorCommand)
HEXAPOD_DDS_TYPE(ActuatorFeedback)
HEXAPOD_DDS_TYPE(Health)
HEXAPOD_DDS_TYPE(HexapodCommand)
HEXAPOD_DDS_TYPE(TrackTarget)
HEXAPOD_DDS_TYPE(HexapodStatus)
HEXAPOD_DDS_TYPE(HexapodEvent)
HEXAPOD_DDS_TYPE(CommandAck)
HEXAPOD_DDS_TYPE(SimSensorReadings)
HEXAPOD_DDS_TYPE(SimActuatorDrive)
HEXAPOD_DDS_TYPE(SimActuatorStatus)
HEXAPOD_DDS_TYPE(SimTruth)
HEXAPOD_DDS_TYPE(SimFault)
HEXAPOD_DDS_TYPE(TelescopeState)
#undef HEXAPOD_DDS_TYPE

namespace topic {
inline constexpr const char* kSensorLengths = "hexapod/SensorLengths";
inline constexpr const char* kPlatformState = "hexapod/PlatformState";
inline constexpr const char* kSetpoint = "hexapod/Setpoint";
inline constexpr const char* kActuatorCommand = "hexapod/ActuatorCommand";
inline constexpr const char* kActuatorFeedback = "hexapod/ActuatorFeedback";
/// Health: one topic per publishing service, hexapod/Health/<service> (healthTopic()), so
/// that the DDS-Security permissions let each service write only its own (a grant names a
/// topic, not a key). Readers subscribe to the known list (kHealthPublishers); there is no
/// wildcard subscription in DDS.
inline constexpr const char* kHealthPrefix = "hexapod/Health/";
inline constexpr const char* kCommandAck = "hexapod/CommandAck";
inline constexpr const char* kHexapodCommand =
    "hexapod/HexapodCommand";                                       ///< TCS / engineer commands
inline constexpr const char* kTrackTarget = "hexapod/TrackTarget";  ///< time-tagged tracking poses
inline constexpr const char* kHexapodStatus = "hexapod/HexapodStatus";  ///< 20 Hz status, durable
inline constexpr const char* kHexapodEvent = "hexapod/HexapodEvent";    ///< state changes, durable
/// The TCS's view of the telescope (elevation, temperatures, exposing), 10-20 Hz, durable.
inline constexpr const char* kTelescopeState = "hexapod/TelescopeState";
inline constexpr const char* kSimSensorReadings = "hexapod/sim/SensorReadings";
inline constexpr const char* kSimActuatorDrive = "hexapod/sim/ActuatorDrive";
inline constexpr const char* kSimActuatorStatus = "hexapod/sim/ActuatorStatus";
inline constexpr const char* kSimTruth = "hexapod/sim/Truth";
inline constexpr const char* kSimFault = "hexapod/sim/Fault";
/// The Health topic of `service` ("hexapod/Health/controller").
inline std::string healthTopic(std::string_view service) {
  return std::string(kHealthPrefix) + std::string(service);
}
/// Every process that publishes Health (each the only writer of its own topic).
inline constexpr std::array<const char*, 7> kHealthPublishers = {
    "hexapod_sim", "encoder_io",         "state_estimator", "controller",
    "actuator_io", "trajectory_planner", "recorder"};
}  // namespace topic

/// QoS kinds (profile "<kind>.writer" / "<kind>.reader" in the XML file).
namespace qos {
inline constexpr const char* kLoop =
    "loop";  ///< 1 kHz control data: best effort, keep last, deadline
inline constexpr const char* kHealth =
    "health";  ///< heartbeats: reliable, transient local, liveliness
inline constexpr const char* kCommand = "command";  ///< commands and acks: reliable, keep last 32
inline constexpr const char* kStatus =
    "status";  ///< HexapodStatus: reliable, transient local, keep last 1
inline constexpr const char* kEvent =
    "event";  ///< HexapodEvent: reliable, transient local, keep last 16
inline constexpr const char* kTelescope =
    "telescope";  ///< TelescopeState: reliable, transient local, keep last 1
inline constexpr const char* kMonitor =
    "monitor";  ///< tools watching loop topics: best effort, deeper history
}  // namespace qos

}  // namespace hexapod::dds
