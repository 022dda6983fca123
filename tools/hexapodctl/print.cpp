#include "print.hpp"

#include <cmath>
#include <cstdio>

namespace hexapod::ctl {

namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string fmt(const char* f, auto... a) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

// Below half the last printed digit a value prints as 0, not "-0.0000" (nm-level noise).
double shown(double v, double half_digit) { return std::abs(v) < half_digit ? 0.0 : v; }

std::string userPose(const msg::UserPose& p) {
  const auto& t = p.translation_m();
  const auto& r = p.rotation_rad();
  auto mm = [&](int i) { return shown(1e3 * t[i], 5e-5); };
  auto deg = [&](int i) { return shown(kDeg * r[i], 5e-6); };
  return fmt("x %10.4f y %10.4f z %10.4f mm   rx %9.5f ry %9.5f rz %9.5f deg", mm(0), mm(1), mm(2), deg(0), deg(1),
             deg(2));
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += static_cast<char>(c);
    else if (c < 0x20) o += fmt("\\u%04x", c);
    else o += static_cast<char>(c);
  }
  return o + "\"";
}

// JSON has no NaN / inf: write null so a script's parser does not choke on a broken sample.
std::string num(double v) { return std::isfinite(v) ? fmt("%.12g", v) : "null"; }

template <std::size_t N>
std::string arr(const std::array<double, N>& a) {
  std::string o = "[";
  for (std::size_t i = 0; i < N; ++i) o += (i ? "," : "") + num(a[i]);
  return o + "]";
}

std::string poseJson(const msg::UserPose& p) {
  return "{\"translation_m\":" + arr(p.translation_m()) + ",\"rotation_rad\":" + arr(p.rotation_rad()) + "}";
}

}  // namespace

const char* stateName(msg::HexapodState s) {
  switch (s) {
    case msg::HEXAPOD_DISABLED: return "DISABLED";
    case msg::HEXAPOD_ENABLED_IDLE: return "ENABLED_IDLE";
    case msg::HEXAPOD_MOVING: return "MOVING";
    case msg::HEXAPOD_TRACKING: return "TRACKING";
    case msg::HEXAPOD_STOPPING: return "STOPPING";
    case msg::HEXAPOD_FAULT: return "FAULT";
  }
  return "UNKNOWN";
}

const char* resultName(msg::AckResult r) {
  switch (r) {
    case msg::ACK_ACCEPTED: return "accepted";
    case msg::ACK_IN_PROGRESS: return "in progress";
    case msg::ACK_COMPLETED: return "completed";
    case msg::ACK_REJECTED: return "rejected";
    case msg::ACK_FAILED: return "failed";
  }
  return "unknown result";
}

const char* kindName(msg::CommandKind k) {
  static const char* n[] = {"enable", "disable", "move", "move --relative", "home", "stop",
                            "abort", "clear", "pivot", "limits", "track"};
  const auto i = static_cast<unsigned>(k);
  return i < std::size(n) ? n[i] : "?";
}

std::string formatStatus(const msg::HexapodStatus& s, std::uint64_t now_ns) {
  const auto& l = s.limits();
  const auto& pv = s.pivot_m();
  const double age_s = static_cast<double>(static_cast<std::int64_t>(now_ns - s.header().publish_time_ns())) * 1e-9;
  std::string o;
  o += fmt("state       %s   in position: %s (tolerance %.3f um, %.3f urad)   status #%llu, %.2f s old\n",
           stateName(s.state()), s.in_position() ? "yes" : "no", 1e6 * s.in_position_tolerance_m(),
           1e6 * s.in_position_tolerance_rad(), static_cast<unsigned long long>(s.seq()), age_s);
  o += "target      " + userPose(s.target()) + "\n";
  o += "commanded   " + userPose(s.commanded()) + "\n";
  o += "estimated   " + userPose(s.estimated()) + (s.estimate_valid() ? "\n" : "   (NOT VALID)\n");
  o += fmt("pivot       %.4f %.4f %.4f mm (platform frame)\n", 1e3 * pv[0], 1e3 * pv[1], 1e3 * pv[2]);
  o += fmt("limits      %.3f mm/s %.3f mm/s^2 %.3f mm/s^3 | %.4f deg/s %.4f deg/s^2 %.4f deg/s^3\n",
           1e3 * l.translation_velocity_mps(), 1e3 * l.translation_acceleration_mps2(),
           1e3 * l.translation_jerk_mps3(), kDeg * l.rotation_velocity_radps(),
           kDeg * l.rotation_acceleration_radps2(), kDeg * l.rotation_jerk_radps3());
  o += fmt("workspace   x +-%.1f y +-%.1f z +-%.1f mm, rotation %.3f deg\n", 1e3 * l.workspace_translation_m()[0],
           1e3 * l.workspace_translation_m()[1], 1e3 * l.workspace_translation_m()[2],
           kDeg * l.workspace_rotation_rad());
  if (s.active_command_id())
    o += fmt("active      command %llu from %s\n", static_cast<unsigned long long>(s.active_command_id()),
             s.active_sender().to_string().c_str());
  o += s.fault_count() ? fmt("faults      %u: %s\n", s.fault_count(), s.faults().to_string().c_str())
                       : std::string("faults      none\n");
  return o;
}

std::string formatStatusLine(const msg::HexapodStatus& s) {
  return fmt("#%-7llu %-12s %s est ", static_cast<unsigned long long>(s.seq()), stateName(s.state()),
             s.in_position() ? "IN-POS" : "      ") +
         userPose(s.estimated()) + (s.estimate_valid() ? "" : " (NOT VALID)") +
         (s.fault_count() ? " | FAULT: " + s.faults().to_string() : std::string());
}

std::string statusJson(const msg::HexapodStatus& s) {
  const auto& l = s.limits();
  std::string o = "{";
  o += fmt("\"seq\":%llu,", static_cast<unsigned long long>(s.seq()));
  o += fmt("\"publish_time_ns\":%llu,", static_cast<unsigned long long>(s.header().publish_time_ns()));
  o += "\"state\":" + jsonString(stateName(s.state())) + ",";
  o += std::string("\"in_position\":") + (s.in_position() ? "true" : "false") + ",";
  o += "\"in_position_tolerance_m\":" + num(s.in_position_tolerance_m()) + ",";
  o += "\"in_position_tolerance_rad\":" + num(s.in_position_tolerance_rad()) + ",";
  o += "\"target\":" + poseJson(s.target()) + ",";
  o += "\"commanded\":" + poseJson(s.commanded()) + ",";
  o += "\"estimated\":" + poseJson(s.estimated()) + ",";
  o += std::string("\"estimate_valid\":") + (s.estimate_valid() ? "true" : "false") + ",";
  o += "\"pivot_m\":" + arr(s.pivot_m()) + ",";
  o += "\"limits\":{\"translation_velocity_mps\":" + num(l.translation_velocity_mps()) +
       ",\"translation_acceleration_mps2\":" + num(l.translation_acceleration_mps2()) +
       ",\"translation_jerk_mps3\":" + num(l.translation_jerk_mps3()) +
       ",\"rotation_velocity_radps\":" + num(l.rotation_velocity_radps()) +
       ",\"rotation_acceleration_radps2\":" + num(l.rotation_acceleration_radps2()) +
       ",\"rotation_jerk_radps3\":" + num(l.rotation_jerk_radps3()) +
       ",\"workspace_translation_m\":" + arr(l.workspace_translation_m()) +
       ",\"workspace_rotation_rad\":" + num(l.workspace_rotation_rad()) + "},";
  o += fmt("\"active_command_id\":%llu,", static_cast<unsigned long long>(s.active_command_id()));
  o += "\"active_sender\":" + jsonString(s.active_sender().to_string()) + ",";
  o += fmt("\"fault_count\":%u,", s.fault_count());
  o += "\"faults\":" + jsonString(s.faults().to_string()) + "}";
  return o;
}

std::string formatEvent(const msg::HexapodEvent& e) {
  return fmt("event: %s -> %s", stateName(e.from_state()), stateName(e.to_state())) +
         (e.command_id() ? fmt(" (command %llu)", static_cast<unsigned long long>(e.command_id())) : std::string()) +
         (e.text().size() ? ": " + e.text().to_string() : std::string());
}

}  // namespace hexapod::ctl
