#pragma once
// hexapod-console's logic without DDS or sockets (unit-tested in tests/unit/console): what the
// DDS listeners keep (the latest sample of each topic), the JSON frames built from it, the
// decimation of the stream, the session token, and the page's commands parsed into
// HexapodCommand fields. Units: SI inside; the page's numbers are um and arcsec (named so in
// every JSON key: x_um, rx_arcsec).
#include "hexapod/dds/pose_msg.hpp"
#include "hexapod/kinematics/hexapod_geometry.hpp"
#include "hexapod/trajectory/user_frame.hpp"

#include <hexapod/idl/ActuatorCommand.h>
#include <hexapod/idl/ActuatorFeedback.h>
#include <hexapod/idl/CommandAck.h>
#include <hexapod/idl/Health.h>
#include <hexapod/idl/HexapodCommand.h>
#include <hexapod/idl/HexapodStatus.h>
#include <hexapod/idl/PlatformState.h>
#include <hexapod/idl/SensorLengths.h>
#include <hexapod/idl/Setpoint.h>
#include <hexapod/idl/Sim.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hexapod::console {

using Json = nlohmann::ordered_json;

inline constexpr double kUm = 1e6;                                          ///< um per m
inline constexpr double kArcsec = 180.0 / 3.14159265358979323846 * 3600.0;  ///< arcsec per rad

const char* stateName(msg::HexapodState s);        ///< "HEXAPOD_ENABLED_IDLE" (the IDL's names)
const char* resultName(msg::AckResult r);          ///< "ACK_COMPLETED"
const char* kindName(msg::CommandKind k);          ///< "CMD_MOVE_ABSOLUTE"
const char* lifecycleName(msg::LifecycleState s);  ///< "STATE_ENABLED"

/// One acknowledgement of a command this console sent, numbered in arrival order (`n` from 1)
/// so that the page, which may miss frames, shows each once.
struct AckEntry {
  std::uint64_t n = 0;
  msg::CommandAck ack;
  msg::CommandKind kind = msg::CMD_ENABLE;
  std::uint64_t recv_ns = 0;
};

struct HealthEntry {
  msg::Health health;
  std::uint64_t recv_ns = 0;  ///< wall clock at arrival: the age shown is now - this
};

/// The newest sample of every topic the page shows: what the DDS listeners copy under the
/// console's mutex (nothing else happens on a listener thread), and what a frame is built from.
struct Latest {
  std::optional<msg::PlatformState> state;
  std::uint64_t state_recv_ns = 0;
  std::optional<msg::HexapodStatus> status;
  std::uint64_t status_recv_ns = 0;
  std::optional<msg::SensorLengths> sensors;
  std::optional<msg::ActuatorCommand> command;
  std::optional<msg::ActuatorFeedback> feedback;
  std::optional<msg::Setpoint> setpoint;
  std::optional<msg::SimTruth> truth;
  /// Loop latency, sensor sample (source time) -> ActuatorCommand received here, us: the newest
  /// and the largest since the last frame (reset by the frame builder's caller).
  double latency_us = 0, latency_max_us = 0;
  std::map<std::string, HealthEntry> health;
  std::deque<AckEntry> acks;             ///< the newest kMaxAcks
  std::deque<msg::HexapodEvent> events;  ///< the newest kMaxEvents
  std::uint64_t next_ack_n = 1;
  static constexpr std::size_t kMaxAcks = 16, kMaxEvents = 16;

  void addAck(const msg::CommandAck& a, msg::CommandKind kind, std::uint64_t recv_ns);
  void addEvent(const msg::HexapodEvent& e);
  /// Records an ActuatorCommand's loop latency at `recv_ns`.
  void addLatency(const msg::ActuatorCommand& c, std::uint64_t recv_ns);
};

/// What the page needs once (the hello message): the geometry for the 3-D view (joints in
/// their frames, m), the home pose and pivot, the hard workspace.
Json geometryJson(const HexapodGeometry& g);

/// The user-frame pose {x_um, y_um, z_um, rx_arcsec, ry_arcsec, rz_arcsec}.
Json userPoseJson(const trajectory::UserPose& u);
Json userPoseJson(const msg::UserPose& u);
/// {position_m: [3], quaternion: [w, x, y, z]}.
Json basePoseJson(const msg::PlatformPose& p);

/// One frame of the stream: the newest of everything in `l` at wall time `now_ns`. The
/// estimated pose is the newest PlatformState (1 kHz) in the user frame of `geometry`'s home and
/// the status's pivot (the geometry's until a status arrives), so the page is not held back by
/// the status's 20 Hz. `health_stale_s`: a Health older than this is shown stale.
Json buildFrame(const Latest& l, const HexapodGeometry& geometry, std::uint64_t seq,
                std::uint64_t now_ns, double health_stale_s);

/// Decimation of the stream: due(now) is true at most once per period, on the first call at or
/// after each tick; a late call (a stall) does not bring a burst of ticks after it.
class Decimator {
 public:
  explicit Decimator(double rate_hz);  ///< throws std::invalid_argument unless 0 < rate <= 1000
  bool due(double now_s);
  double period() const { return period_; }
  /// The time of the next tick (s, the caller's clock), for the sender's sleep.
  double next() const { return next_; }

 private:
  double period_;
  double next_ = -1;  ///< < 0: the first call is due
};

/// 32 hex digits (128 bits) from the kernel's random source (std::random_device).
std::string makeToken();
/// Compares in time independent of where they differ (a token is a secret).
bool tokenEquals(std::string_view a, std::string_view b);
/// The value of `key` in the query of a request target ("/ws?token=ab12"), %XX and '+'
/// decoded; nullopt when absent.
std::optional<std::string> queryParam(std::string_view target, std::string_view key);
/// The path of a request target without its query ("/ws").
std::string_view targetPath(std::string_view target);
/// The URL the console prints and writes to console.url.
std::string consoleUrl(const std::string& host, int port, const std::string& token);

/// A command from the page that cannot be sent (a person reads `what()`, shown as the ack).
class CommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a page's command message into the fields of a HexapodCommand (kind, target, and the
/// deadline `valid_until_ns` = now + valid_for_s; command_id, sender and send time are the TCS
/// client's). Accepted:
///   {"type": "command", "kind": "enable"|"disable"|"move"|"home"|"stop"|"abort"|"clear_fault",
///    "relative": bool (move; default false),
///    "target": {"x_um", "y_um", "z_um", "rx_arcsec", "ry_arcsec", "rz_arcsec"} (move; each a
///    finite number, an absent axis 0)}
/// Throws CommandError naming the field that is wrong. Whether the pose is reachable is the
/// planner's to judge (its refusal comes back as the ack); only values that are not a pose at
/// all (non-finite, above 10 m or 2 pi rad) are refused here.
msg::HexapodCommand parseCommand(const Json& j, std::uint64_t now_ns, double valid_for_s);
/// The same from the message text (throws CommandError for text that is not JSON).
msg::HexapodCommand parseCommandText(std::string_view text, std::uint64_t now_ns,
                                     double valid_for_s);

/// The console's own answer to a command it did not send (no session, malformed): shown by
/// the page in the same place as the planner's acks.
Json refusalJson(std::string_view kind, std::string_view reason);

}  // namespace hexapod::console
