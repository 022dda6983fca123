#include "print.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace hexapod::ctl {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// Key order as documented (ordered_json); the library escapes strings and writes NaN / inf as
// null, so a script's parser does not choke on a broken sample.
using Json = nlohmann::ordered_json;

// Below half the last printed digit a value prints as 0, not "-0.0000" (nm-level noise).
double shown(double v, double half_digit) { return std::abs(v) < half_digit ? 0.0 : v; }

std::string userPose(const msg::UserPose& p) {
  const auto& t = p.translation_m();
  const auto& r = p.rotation_rad();
  auto mm = [&](int i) { return shown(1e3 * t[i], 5e-5); };
  auto deg = [&](int i) { return shown(kDeg * r[i], 5e-6); };
  return fmt::format("x {:10.4f} y {:10.4f} z {:10.4f} mm   rx {:9.5f} ry {:9.5f} rz {:9.5f} deg",
                     mm(0), mm(1), mm(2), deg(0), deg(1), deg(2));
}

Json poseJson(const msg::UserPose& p) {
  return Json{{"translation_m", p.translation_m()}, {"rotation_rad", p.rotation_rad()}};
}

}  // namespace

const char* stateName(msg::HexapodState s) {
  switch (s) {
    case msg::HEXAPOD_DISABLED:
      return "DISABLED";
    case msg::HEXAPOD_ENABLED_IDLE:
      return "ENABLED_IDLE";
    case msg::HEXAPOD_MOVING:
      return "MOVING";
    case msg::HEXAPOD_TRACKING:
      return "TRACKING";
    case msg::HEXAPOD_STOPPING:
      return "STOPPING";
    case msg::HEXAPOD_FAULT:
      return "FAULT";
  }
  return "UNKNOWN";
}

const char* resultName(msg::AckResult r) {
  switch (r) {
    case msg::ACK_ACCEPTED:
      return "accepted";
    case msg::ACK_IN_PROGRESS:
      return "in progress";
    case msg::ACK_COMPLETED:
      return "completed";
    case msg::ACK_REJECTED:
      return "rejected";
    case msg::ACK_FAILED:
      return "failed";
  }
  return "unknown result";
}

const char* kindName(msg::CommandKind k) {
  static const char* n[] = {"enable", "disable", "move",  "move --relative", "home", "stop",
                            "abort",  "clear",   "pivot", "limits",          "track"};
  const auto i = static_cast<unsigned>(k);
  return i < std::size(n) ? n[i] : "?";
}

std::string formatStatus(const msg::HexapodStatus& s, std::uint64_t now_ns) {
  const auto& l = s.limits();
  const auto& pv = s.pivot_m();
  const double age_s =
      static_cast<double>(static_cast<std::int64_t>(now_ns - s.header().publish_time_ns())) * 1e-9;
  std::string o;
  o += fmt::format(
      "state       {}   in position: {} (tolerance {:.3f} um, {:.3f} urad)   status #{}, {:.2f} s "
      "old\n",
      stateName(s.state()), s.in_position() ? "yes" : "no", 1e6 * s.in_position_tolerance_m(),
      1e6 * s.in_position_tolerance_rad(), s.seq(), age_s);
  o += "target      " + userPose(s.target()) + "\n";
  o += "commanded   " + userPose(s.commanded()) + "\n";
  o += "estimated   " + userPose(s.estimated()) + (s.estimate_valid() ? "\n" : "   (NOT VALID)\n");
  o += fmt::format("pivot       {:.4f} {:.4f} {:.4f} mm (platform frame)\n", 1e3 * pv[0],
                   1e3 * pv[1], 1e3 * pv[2]);
  o += fmt::format(
      "limits      {:.3f} mm/s {:.3f} mm/s^2 {:.3f} mm/s^3 | {:.4f} deg/s {:.4f} deg/s^2 {:.4f} "
      "deg/s^3\n",
      1e3 * l.translation_velocity_mps(), 1e3 * l.translation_acceleration_mps2(),
      1e3 * l.translation_jerk_mps3(), kDeg * l.rotation_velocity_radps(),
      kDeg * l.rotation_acceleration_radps2(), kDeg * l.rotation_jerk_radps3());
  o += fmt::format("workspace   x +-{:.1f} y +-{:.1f} z +-{:.1f} mm, rotation {:.3f} deg\n",
                   1e3 * l.workspace_translation_m()[0], 1e3 * l.workspace_translation_m()[1],
                   1e3 * l.workspace_translation_m()[2], kDeg * l.workspace_rotation_rad());
  if (s.active_command_id())
    o += fmt::format("active      command {} from {}\n", s.active_command_id(),
                     s.active_sender().to_string());
  o += s.fault_count()
           ? fmt::format("faults      {}: {}\n", s.fault_count(), s.faults().to_string())
           : std::string("faults      none\n");
  return o;
}

std::string formatStatusLine(const msg::HexapodStatus& s) {
  return fmt::format("#{:<7} {:<12} {} est ", s.seq(), stateName(s.state()),
                     s.in_position() ? "IN-POS" : "      ") +
         userPose(s.estimated()) + (s.estimate_valid() ? "" : " (NOT VALID)") +
         (s.fault_count() ? " | FAULT: " + s.faults().to_string() : std::string());
}

std::string statusJson(const msg::HexapodStatus& s) {
  const auto& l = s.limits();
  const Json o{
      {"seq", s.seq()},
      {"publish_time_ns", s.header().publish_time_ns()},
      {"state", stateName(s.state())},
      {"in_position", s.in_position()},
      {"in_position_tolerance_m", s.in_position_tolerance_m()},
      {"in_position_tolerance_rad", s.in_position_tolerance_rad()},
      {"target", poseJson(s.target())},
      {"commanded", poseJson(s.commanded())},
      {"estimated", poseJson(s.estimated())},
      {"estimate_valid", s.estimate_valid()},
      {"pivot_m", s.pivot_m()},
      {"limits",
       {{"translation_velocity_mps", l.translation_velocity_mps()},
        {"translation_acceleration_mps2", l.translation_acceleration_mps2()},
        {"translation_jerk_mps3", l.translation_jerk_mps3()},
        {"rotation_velocity_radps", l.rotation_velocity_radps()},
        {"rotation_acceleration_radps2", l.rotation_acceleration_radps2()},
        {"rotation_jerk_radps3", l.rotation_jerk_radps3()},
        {"workspace_translation_m", l.workspace_translation_m()},
        {"workspace_rotation_rad", l.workspace_rotation_rad()}}},
      {"active_command_id", s.active_command_id()},
      {"active_sender", s.active_sender().to_string()},
      {"fault_count", s.fault_count()},
      {"faults", s.faults().to_string()},
  };
  // replace: a sender or fault text that is not UTF-8 is written with U+FFFD, not thrown.
  return o.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string formatEvent(const msg::HexapodEvent& e) {
  return fmt::format("event: {} -> {}", stateName(e.from_state()), stateName(e.to_state())) +
         (e.command_id() ? fmt::format(" (command {})", e.command_id()) : std::string()) +
         (e.text().size() ? ": " + e.text().to_string() : std::string());
}

}  // namespace hexapod::ctl
