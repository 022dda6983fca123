// Types in recordings from Fast DDS itself: every topic type of idl/*.idl (and DecoderTest.idl
// for the kinds the project does not use yet) is serialized by its static PubSubType and read
// back through describeType -> TypeDefinition -> TypeDecoder (DynamicType / DynamicData); every
// field must come back with its value, and nothing else.
// ~460 lines, one file: one SECTION per idl/ type, side by side so a new type's section is
// written next to its siblings.
#include <catch2/catch.hpp>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <charconv>
#include <map>
#include <random>
#include <string>
#include <vector>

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
#include <hexapod/idl/register_types.hpp>

#include "DecoderTestPubSubTypes.h"
#include "hexapod/telemetry/type_decoder.hpp"

using namespace hexapod::telemetry;
namespace msg = hexapod::msg;

namespace {

// Fills a sample with random values and remembers the text each path must decode to.
struct Filler {
  std::mt19937_64 rng{12345};
  std::map<std::string, std::string> want;

  template <class T>
  static std::string exact(T v) {
    char b[64];
    auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
  }
  void set(const std::string& p, double& v) {
    v = std::uniform_real_distribution<double>(-10, 10)(rng) * 1e-3;
    want[p] = exact(v);
  }
  void set(const std::string& p, float& v) {
    v = static_cast<float>(std::uniform_real_distribution<double>(-10, 10)(rng));
    want[p] = exact(v);
  }
  void set(const std::string& p, bool& v) {
    v = rng() & 1;
    want[p] = v ? "true" : "false";
  }
  void set(const std::string& p, std::uint64_t& v) {
    v = rng();
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::int64_t& v) {
    v = static_cast<std::int64_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::uint32_t& v) {
    v = static_cast<std::uint32_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::int32_t& v) {
    v = static_cast<std::int32_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::int16_t& v) {
    v = static_cast<std::int16_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::uint16_t& v) {
    v = static_cast<std::uint16_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, std::uint8_t& v) {
    v = static_cast<std::uint8_t>(rng());
    want[p] = std::to_string(v);
  }
  void set(const std::string& p, char& v) {
    v = static_cast<char>('a' + rng() % 26);
    want[p] = std::string(1, v);
  }
  std::string text(std::size_t n) {
    static const char kChars[] = "abc XYZ \"quoted\" back\\slash,;\t";
    std::string s;
    for (std::size_t k = 0; k < n; ++k) s += kChars[rng() % (sizeof kChars - 1)];
    return s;
  }
  template <std::size_t N>
  void set(const std::string& p, eprosima::fastrtps::fixed_string<N>& v) {
    const std::string s = text(N);  // a bounded string filled to its bound
    v = s;
    want[p] = s;
  }
  void set(const std::string& p, std::string& v) {
    v = text(40);
    want[p] = v;
  }
  template <class E, std::size_t N>
  void pick(const std::string& p, E& v, const char* const (&names)[N]) {
    const auto k = rng() % N;
    v = static_cast<E>(k);
    want[p] = names[k];
  }
  template <class T, std::size_t N>
  void set(const std::string& p, std::array<T, N>& a) {
    for (std::size_t k = 0; k < N; ++k) set(p + "[" + std::to_string(k) + "]", a[k]);
  }
};

const char* const kActuatorMode[] = {"ACTUATOR_BRAKE", "ACTUATOR_FORCE"};
const char* const kHexState[] = {"HEXAPOD_DISABLED", "HEXAPOD_ENABLED_IDLE", "HEXAPOD_MOVING",
                                 "HEXAPOD_TRACKING", "HEXAPOD_STOPPING",     "HEXAPOD_FAULT"};

void fill(Filler& f, const std::string& p, msg::SampleHeader& h) {
  f.set(p + ".source_time_ns", h.source_time_ns());
  f.set(p + ".source_seq", h.source_seq());
  f.set(p + ".publish_time_ns", h.publish_time_ns());
}
void fill(Filler& f, const std::string& p, msg::PlatformPose& x) {
  f.set(p + ".position_m", x.position_m());
  f.set(p + ".quaternion", x.quaternion());
}
void fill(Filler& f, const std::string& p, msg::UserPose& x) {
  f.set(p + ".translation_m", x.translation_m());
  f.set(p + ".rotation_rad", x.rotation_rad());
}
void fill(Filler& f, const std::string& p, msg::MotionLimits& x) {
  f.set(p + ".translation_velocity_mps", x.translation_velocity_mps());
  f.set(p + ".translation_acceleration_mps2", x.translation_acceleration_mps2());
  f.set(p + ".translation_jerk_mps3", x.translation_jerk_mps3());
  f.set(p + ".rotation_velocity_radps", x.rotation_velocity_radps());
  f.set(p + ".rotation_acceleration_radps2", x.rotation_acceleration_radps2());
  f.set(p + ".rotation_jerk_radps3", x.rotation_jerk_radps3());
  f.set(p + ".workspace_translation_m", x.workspace_translation_m());
  f.set(p + ".workspace_rotation_rad", x.workspace_rotation_rad());
}

// "pose.position_m[2]" -> "position_m": the member whose name gives the unit.
std::string leafName(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string s = dot == std::string::npos ? path : path.substr(dot + 1);
  return s.substr(0, s.find('['));
}

std::unique_ptr<TypeDecoder> decoderFor(const std::string& name) {
  hexapod::idl::registerAllTypes();
  pb::TypeDefinition def;
  std::string why;
  REQUIRE(describeType(name, def, &why));
  INFO(why);
  CHECK(def.type_objects_size() >= 1);
  // What a recording holds: the definition goes through its own Protobuf bytes.
  pb::TypeDefinition read;
  REQUIRE(read.ParseFromString(def.SerializeAsString()));
  return TypeDecoder::load(read);
}

// Serializes `x` with its static type, decodes it dynamically, compares with what was filled.
template <class PubSub, class T>
void roundTrip(const std::string& name, T& x, const Filler& f) {
  PubSub pst;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pst.getSerializedSizeProvider(&x)());
  REQUIRE(pst.serialize(&x, &payload));
  const auto dec = decoderFor(name);
  std::vector<FieldValue> out;
  dec->decode(payload.data, payload.length, out);
  std::map<std::string, std::string> got;
  for (const auto& v : out) {
    REQUIRE(v.unit != nullptr);
    CHECK(*v.unit == unitFromFieldName(leafName(v.path)));
    got[v.path] = v.value.text();
  }
  CHECK(got == f.want);
  CHECK(out.size() == f.want.size());
}

}  // namespace

TEST_CASE("units come from field-name suffixes", "[telemetry][decoder]") {
  CHECK(unitFromFieldName("position_m") == "m");
  CHECK(unitFromFieldName("force_n") == "N");
  CHECK(unitFromFieldName("publish_time_ns") == "ns");
  CHECK(unitFromFieldName("rotation_rad") == "rad");
  CHECK(unitFromFieldName("rotation_acceleration_radps2") == "rad/s^2");
  CHECK(unitFromFieldName("translation_jerk_mps3") == "m/s^3");
  CHECK(unitFromFieldName("sensor_velocity_mps") == "m/s");
  CHECK(unitFromFieldName("loop_rate_hz") == "Hz");
  CHECK(unitFromFieldName("quaternion").empty());
  CHECK(unitFromFieldName("counter").empty());
  CHECK(unitFromFieldName("_m").empty());  // a suffix alone is no name
}

TEST_CASE("every project type round-trips through its stored TypeObject", "[telemetry][decoder]") {
  Filler f;
  SECTION("SensorLengths") {
    msg::SensorLengths x;
    fill(f, "header", x.header());
    f.set("length_m", x.length_m());
    const char* const names[] = {
        "CHANNEL_OK",           "CHANNEL_OUT_OF_RANGE", "CHANNEL_RATE_EXCEEDED",
        "CHANNEL_DEVICE_ERROR", "CHANNEL_STALE",        "CHANNEL_NOT_FINITE"};
    for (int k = 0; k < 6; ++k) f.pick("status[" + std::to_string(k) + "]", x.status()[k], names);
    f.set("all_ok", x.all_ok());
    f.set("temperatures_measured", x.temperatures_measured());
    f.set("bar_temperature_k", x.bar_temperature_k());
    f.set("structure_temperature_k", x.structure_temperature_k());
    roundTrip<msg::SensorLengthsPubSubType>("hexapod::msg::SensorLengths", x, f);
  }
  SECTION("PlatformState") {
    msg::PlatformState x;
    fill(f, "header", x.header());
    fill(f, "pose", x.pose());
    f.set("valid", x.valid());
    const char* const names[] = {"ESTIMATE_NONE", "ESTIMATE_TRACKED", "ESTIMATE_GLOBAL"};
    f.pick("source", x.source(), names);
    f.set("residual_m", x.residual_m());
    f.set("condition", x.condition());
    f.set("sensor_lengths_m", x.sensor_lengths_m());
    f.set("reason", x.reason());
    f.set("check_residual_m", x.check_residual_m());
    f.set("check_threshold_m", x.check_threshold_m());
    roundTrip<msg::PlatformStatePubSubType>("hexapod::msg::PlatformState", x, f);
  }
  SECTION("Setpoint") {
    msg::Setpoint x;
    fill(f, "header", x.header());
    f.set("enable", x.enable());
    fill(f, "pose", x.pose());
    f.set("sensor_lengths_m", x.sensor_lengths_m());
    f.set("sensor_velocity_mps", x.sensor_velocity_mps());
    f.set("move_id", x.move_id());
    f.set("in_motion", x.in_motion());
    roundTrip<msg::SetpointPubSubType>("hexapod::msg::Setpoint", x, f);
  }
  SECTION("ActuatorCommand") {
    msg::ActuatorCommand x;
    fill(f, "header", x.header());
    f.pick("mode", x.mode(), kActuatorMode);
    f.set("force_n", x.force_n());
    f.set("state", x.state());
    f.set("fault_code", x.fault_code());
    f.set("input_stale", x.input_stale());
    roundTrip<msg::ActuatorCommandPubSubType>("hexapod::msg::ActuatorCommand", x, f);
  }
  SECTION("ActuatorFeedback") {
    msg::ActuatorFeedback x;
    fill(f, "header", x.header());
    f.pick("mode", x.mode(), kActuatorMode);
    f.set("force_n", x.force_n());
    f.set("motor_position_m", x.motor_position_m());
    f.set("saturated", x.saturated());
    f.set("brake_engaged", x.brake_engaged());
    f.set("fault_code", x.fault_code());
    f.set("fault_channel", x.fault_channel());
    f.set("refused", x.refused());
    f.set("motor_seq", x.motor_seq());
    roundTrip<msg::ActuatorFeedbackPubSubType>("hexapod::msg::ActuatorFeedback", x, f);
  }
  SECTION("Health") {
    msg::Health x;
    f.set("service", x.service());
    const char* const names[] = {"STATE_STARTING", "STATE_STANDBY", "STATE_DISABLED",
                                 "STATE_ENABLED",  "STATE_FAULT",   "STATE_STOPPING"};
    f.pick("state", x.state(), names);
    const char* const reasons[] = {"REASON_NONE",
                                   "REASON_WAITING_FOR_INPUT",
                                   "REASON_INPUT_MISSING",
                                   "REASON_SENSOR_CHANNEL",
                                   "REASON_POSE_INVALID",
                                   "REASON_CONTROL_FAULT",
                                   "REASON_PLANNER_FAULT",
                                   "REASON_BRAKED",
                                   "REASON_SERVICE_SPECIFIC",
                                   "REASON_ACTUATOR_FAULT"};
    f.pick("reason", x.reason(), reasons);
    f.set("error_code", x.error_code());
    f.set("text", x.text());
    f.set("publish_time_ns", x.publish_time_ns());
    f.set("counter", x.counter());
    f.set("cycles", x.cycles());
    f.set("overruns", x.overruns());
    f.set("loop_rate_hz", x.loop_rate_hz());
    f.set("peer_clock_offset_s", x.peer_clock_offset_s());
    f.set("peer_clock_offset_from", x.peer_clock_offset_from());
    f.set("clock_offset_warning", x.clock_offset_warning());
    roundTrip<msg::HealthPubSubType>("hexapod::msg::Health", x, f);
  }
  SECTION("HexapodCommand") {
    msg::HexapodCommand x;
    f.set("command_id", x.command_id());
    f.set("sender", x.sender());
    const char* const names[] = {"CMD_ENABLE",        "CMD_DISABLE",     "CMD_MOVE_ABSOLUTE",
                                 "CMD_MOVE_RELATIVE", "CMD_HOME",        "CMD_STOP",
                                 "CMD_ABORT",         "CMD_CLEAR_FAULT", "CMD_SET_PIVOT",
                                 "CMD_SET_LIMITS",    "CMD_TRACK"};
    f.pick("kind", x.kind(), names);
    f.set("send_time_ns", x.send_time_ns());
    f.set("valid_until_ns", x.valid_until_ns());
    fill(f, "target", x.target());
    f.set("pivot_m", x.pivot_m());
    fill(f, "limits", x.limits());
    f.set("track_id", x.track_id());
    const char* const switches[] = {"COMPENSATION_KEEP", "COMPENSATION_ON", "COMPENSATION_OFF"};
    f.pick("compensation", x.compensation(), switches);
    roundTrip<msg::HexapodCommandPubSubType>("hexapod::msg::HexapodCommand", x, f);
  }
  SECTION("CommandAck") {
    msg::CommandAck x;
    f.set("command_id", x.command_id());
    f.set("sender", x.sender());
    const char* const names[] = {"ACK_ACCEPTED", "ACK_IN_PROGRESS", "ACK_COMPLETED",
                                 "ACK_REJECTED", "ACK_FAILED",      "ACK_UNAUTHORIZED"};
    f.pick("result", x.result(), names);
    f.set("reason", x.reason());
    f.set("publish_time_ns", x.publish_time_ns());
    f.set("planned_duration_s", x.planned_duration_s());
    f.set("planned_distance_m", x.planned_distance_m());
    f.set("planned_rotation_rad", x.planned_rotation_rad());
    f.set("identity", x.identity());
    roundTrip<msg::CommandAckPubSubType>("hexapod::msg::CommandAck", x, f);
  }
  SECTION("TrackTarget") {
    msg::TrackTarget x;
    f.set("track_id", x.track_id());
    f.set("sender", x.sender());
    f.set("seq", x.seq());
    f.set("target_time_ns", x.target_time_ns());
    fill(f, "pose", x.pose());
    roundTrip<msg::TrackTargetPubSubType>("hexapod::msg::TrackTarget", x, f);
  }
  SECTION("HexapodStatus") {
    msg::HexapodStatus x;
    fill(f, "header", x.header());
    f.set("seq", x.seq());
    f.pick("state", x.state(), kHexState);
    f.set("in_position", x.in_position());
    f.set("in_position_tolerance_m", x.in_position_tolerance_m());
    f.set("in_position_tolerance_rad", x.in_position_tolerance_rad());
    fill(f, "target", x.target());
    fill(f, "commanded", x.commanded());
    fill(f, "estimated", x.estimated());
    f.set("estimate_valid", x.estimate_valid());
    fill(f, "commanded_base", x.commanded_base());
    fill(f, "estimated_base", x.estimated_base());
    f.set("pivot_m", x.pivot_m());
    fill(f, "limits", x.limits());
    f.set("active_command_id", x.active_command_id());
    f.set("active_sender", x.active_sender());
    f.set("fault_count", x.fault_count());
    f.set("faults", x.faults());
    f.set("compensation_configured", x.compensation_configured());
    f.set("compensation_enabled", x.compensation_enabled());
    f.set("compensation_frozen", x.compensation_frozen());
    f.set("compensation_catching_up", x.compensation_catching_up());
    fill(f, "compensation", x.compensation());
    f.set("telescope_received", x.telescope_received());
    f.set("telescope_stale", x.telescope_stale());
    f.set("telescope_elevation_rad", x.telescope_elevation_rad());
    f.set("exposing", x.exposing());
    roundTrip<msg::HexapodStatusPubSubType>("hexapod::msg::HexapodStatus", x, f);
  }
  SECTION("HexapodEvent") {
    msg::HexapodEvent x;
    f.set("seq", x.seq());
    f.set("time_ns", x.time_ns());
    f.pick("from_state", x.from_state(), kHexState);
    f.pick("to_state", x.to_state(), kHexState);
    f.set("command_id", x.command_id());
    f.set("text", x.text());
    roundTrip<msg::HexapodEventPubSubType>("hexapod::msg::HexapodEvent", x, f);
  }
  SECTION("SimSensorReadings") {
    msg::SimSensorReadings x;
    fill(f, "header", x.header());
    f.set("sim_time_ns", x.sim_time_ns());
    f.set("length_m", x.length_m());
    f.set("status_bits", x.status_bits());
    f.set("lockstep", x.lockstep());
    f.set("temperatures_measured", x.temperatures_measured());
    f.set("bar_temperature_k", x.bar_temperature_k());
    f.set("structure_temperature_k", x.structure_temperature_k());
    roundTrip<msg::SimSensorReadingsPubSubType>("hexapod::msg::SimSensorReadings", x, f);
  }
  SECTION("SimActuatorDrive") {
    msg::SimActuatorDrive x;
    fill(f, "header", x.header());
    f.set("brake", x.brake());
    f.set("force_n", x.force_n());
    roundTrip<msg::SimActuatorDrivePubSubType>("hexapod::msg::SimActuatorDrive", x, f);
  }
  SECTION("SimActuatorStatus") {
    msg::SimActuatorStatus x;
    fill(f, "header", x.header());
    f.set("force_n", x.force_n());
    f.set("motor_position_m", x.motor_position_m());
    f.set("saturated", x.saturated());
    f.set("brake_engaged", x.brake_engaged());
    roundTrip<msg::SimActuatorStatusPubSubType>("hexapod::msg::SimActuatorStatus", x, f);
  }
  SECTION("SimTruth") {
    msg::SimTruth x;
    fill(f, "header", x.header());
    f.set("sim_time_ns", x.sim_time_ns());
    fill(f, "pose", x.pose());
    f.set("sensor_lengths_m", x.sensor_lengths_m());
    f.set("actuator_lengths_m", x.actuator_lengths_m());
    f.set("sensor_fault", x.sensor_fault());
    f.set("actuator_fault", x.actuator_fault());
    f.set("elevation_rad", x.elevation_rad());
    f.set("structure_temperature_k", x.structure_temperature_k());
    f.set("disturbance_wrench", x.disturbance_wrench());
    roundTrip<msg::SimTruthPubSubType>("hexapod::msg::SimTruth", x, f);
  }
  SECTION("TelescopeState") {
    msg::TelescopeState x;
    fill(f, "header", x.header());
    f.set("elevation_rad", x.elevation_rad());
    f.set("azimuth_rad", x.azimuth_rad());
    f.set("ambient_temperature_k", x.ambient_temperature_k());
    f.set("structure_temperature_k", x.structure_temperature_k());
    f.set("has_part_temperatures", x.has_part_temperatures());
    f.set("actuator_temperature_k", x.actuator_temperature_k());
    f.set("sensor_bar_temperature_k", x.sensor_bar_temperature_k());
    f.set("exposing", x.exposing());
    roundTrip<msg::TelescopeStatePubSubType>("hexapod::msg::TelescopeState", x, f);
  }
  SECTION("SimFault") {
    msg::SimFault x;
    fill(f, "header", x.header());
    f.set("command_id", x.command_id());
    const char* const names[] = {
        "FAULT_NONE",         "FAULT_SENSOR_STUCK",  "FAULT_SENSOR_DROP",
        "FAULT_SENSOR_JUMP",  "FAULT_ACTUATOR_DEAD", "FAULT_ACTUATOR_SATURATED",
        "FAULT_SENSOR_NOISE", "FAULT_SENSOR_DRIFT",  "FAULT_ACTUATOR_PARTIAL"};
    f.pick("kind", x.kind(), names);
    f.set("channel", x.channel());
    f.set("value", x.value());
    roundTrip<msg::SimFaultPubSubType>("hexapod::msg::SimFault", x, f);
  }
}

TEST_CASE("sequences, typedefs, nested arrays and every primitive round-trip",
          "[telemetry][decoder]") {
  Filler f;
  decodertest::Everything x;
  f.set("id", x.id());
  f.set("flag", x.flag());
  f.set("o", x.o());
  f.set("s", x.s());
  f.set("us", x.us());
  f.set("big", x.big());
  f.set("u64", x.u64());
  f.set("force_n", x.force_n());
  f.set("angle_rad", x.angle_rad());
  f.set("v.x_m", x.v().x_m());
  f.set("v.y_m", x.v().y_m());
  f.set("v.z_m", x.v().z_m());
  x.seq().resize(8);  // filled to its bound
  for (std::size_t k = 0; k < 8; ++k) f.set("seq[" + std::to_string(k) + "]", x.seq()[k]);
  x.points().resize(3);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string p = "points[" + std::to_string(k) + "]";
    f.set(p + ".x_m", x.points()[k].x_m());
    f.set(p + ".y_m", x.points()[k].y_m());
    f.set(p + ".z_m", x.points()[k].z_m());
  }
  // counts stays empty: an empty sequence gives no values.
  f.set("label", x.label());
  x.tag("12345678");
  f.want["tag"] = "12345678";
  const char* const modes[] = {"IDLE", "RUN", "FAULT"};
  f.pick("mode", x.mode(), modes);
  f.pick("modes[0]", x.modes()[0], modes);
  f.pick("modes[1]", x.modes()[1], modes);
  f.set("c", x.c());
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j)
      f.set("m[" + std::to_string(i) + "][" + std::to_string(j) + "]", x.m()[i][j]);
  }
  x.names()[0] = "ab";
  x.names()[1] = "wxyz";
  f.want["names[0]"] = "ab";
  f.want["names[1]"] = "wxyz";
  roundTrip<decodertest::EverythingPubSubType>("decodertest::Everything", x, f);

  SECTION("columns come from the type, sequences as []") {
    const auto dec = decoderFor("decodertest::Everything");
    std::map<std::string, TypeDecoder::Column> cols;
    for (const auto& c : dec->columns()) cols[c.name] = c;
    REQUIRE(cols.count("points[].y_m"));
    CHECK(cols["points[].y_m"].sequence);
    CHECK(cols["points[].y_m"].unit == "m");
    CHECK(cols["m[1][0]"].numeric);
    CHECK_FALSE(cols["m[1][0]"].sequence);
    CHECK_FALSE(cols["label"].numeric);
    CHECK_FALSE(cols["mode"].numeric);
    CHECK(cols["force_n"].unit == "N");
    CHECK(cols.count("counts[]"));
    CHECK(cols.size() == 31);
  }
}
