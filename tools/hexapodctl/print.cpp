#include "print.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <ctime>

namespace hexapod::ctl {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kArcsec = 3600 * kDeg;

using Quat = std::array<double, 4>;  // w x y z

Quat mul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// The user frame's rotation R = Rz(rz) Ry(ry) Rx(rx) as a quaternion.
Quat userRotation(const std::array<double, 3>& r) {
  auto axis = [](int i, double a) {
    Quat q{std::cos(a / 2), 0, 0, 0};
    q[1 + i] = std::sin(a / 2);
    return q;
  };
  return mul(axis(2, r[2]), mul(axis(1, r[1]), axis(0, r[0])));
}

// The rotation angle between two orientations (rad), sign of the quaternion ignored; atan2 of
// the relative rotation keeps sub-arcsec angles exact where acos of a dot product would not.
double angleBetween(const Quat& a, const Quat& b) {
  const Quat r = mul(a, Quat{b[0], -b[1], -b[2], -b[3]});
  const double v = std::sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  if (!(v + std::abs(r[0]) > 0)) return NAN;  // a zero or NaN quaternion
  return 2 * std::atan2(v, std::abs(r[0]));
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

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
    case msg::ACK_UNAUTHORIZED:
      return "unauthorized";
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
  if (s.compensation_configured())
    o += "compensation " + std::string(s.compensation_enabled() ? "on" : "off") +
         (s.compensation_frozen()        ? " (held)"
          : s.compensation_catching_up() ? " (catching up)"
                                         : "") +
         ", applied " + userPose(s.compensation()) + "\n";
  else
    o += "compensation not configured\n";
  o += s.telescope_received()
           ? fmt::format("telescope   elevation {:.3f} deg{}{}\n",
                         kDeg * s.telescope_elevation_rad(), s.exposing() ? ", EXPOSING" : "",
                         s.telescope_stale() ? " (stale)" : "")
           : std::string("telescope   no TelescopeState received\n");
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
      {"compensation",
       {{"configured", s.compensation_configured()},
        {"enabled", s.compensation_enabled()},
        {"frozen", s.compensation_frozen()},
        {"catching_up", s.compensation_catching_up()},
        {"applied", poseJson(s.compensation())}}},
      {"telescope",
       {{"received", s.telescope_received()},
        {"stale", s.telescope_stale()},
        {"elevation_rad", s.telescope_elevation_rad()},
        {"exposing", s.exposing()}}},
  };
  // replace: a sender or fault text that is not UTF-8 is written with U+FFFD, not thrown.
  return o.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string formatEvent(const msg::HexapodEvent& e, std::uint64_t watch_start_ns) {
  return isoUtc(e.time_ns()) +
         (e.time_ns() < watch_start_ns ? " event (before this watch): " : " event: ") +
         fmt::format("{} -> {}", stateName(e.from_state()), stateName(e.to_state())) +
         (e.command_id() ? fmt::format(" (command {})", e.command_id()) : std::string()) +
         (e.text().size() ? ": " + e.text().to_string() : std::string());
}

std::string isoUtc(std::uint64_t wall_ns) {
  const auto secs = static_cast<std::time_t>(wall_ns / 1000000000u);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, (wall_ns / 1000000u) % 1000u);
}

std::string formatPlan(const msg::CommandAck& a) {
  const std::string way = fmt::format("{:.3f} mm, {:.4f} deg", 1e3 * a.planned_distance_m(),
                                      kDeg * a.planned_rotation_rad());
  if (a.planned_duration_s() <= 0) return "open-ended";
  return fmt::format("{:.1f} s, ", a.planned_duration_s()) + way;
}

std::string formatProgress(double elapsed_s, const msg::CommandAck& accepted,
                           const msg::HexapodStatus* s) {
  const double planned = accepted.planned_duration_s();
  std::string o = s ? fmt::format("{:<9} ", stateName(s->state())) : std::string();
  o += planned > 0
           ? fmt::format("{:6.1f} s, {:5.1f} s left", elapsed_s, std::max(0.0, planned - elapsed_s))
           : fmt::format("{:6.1f} s (open-ended)", elapsed_s);
  if (!s) return o + " | no status yet";
  const auto& target = s->target();
  const auto& cmd = s->commanded();
  o += fmt::format(" | to go {:8.3f} mm {:7.4f} deg",
                   shown(1e3 * distance(target.translation_m(), cmd.translation_m()), 5e-4),
                   shown(kDeg * angleBetween(userRotation(target.rotation_rad()),
                                             userRotation(cmd.rotation_rad())),
                         5e-5));
  if (!s->estimate_valid()) return o + " | error: no valid estimate";
  const auto& qc = s->commanded_base().quaternion();
  const auto& qe = s->estimated_base().quaternion();
  o += fmt::format(
      " | error {:7.2f} um {:6.2f} arcsec",
      shown(1e6 * distance(cmd.translation_m(), s->estimated().translation_m()), 5e-3),
      shown(kArcsec * angleBetween({qc[0], qc[1], qc[2], qc[3]}, {qe[0], qe[1], qe[2], qe[3]}),
            5e-3));
  return o;
}

std::string ProgressLine::update(const std::string& line, double now_s, std::uint64_t wall_ns) {
  if (terminal_) {
    shown_ = true;
    return "\r" + line + "\x1b[K";  // erase what a longer earlier line left
  }
  if (shown_ && now_s - last_s_ < 1.0) return {};
  shown_ = true;
  last_s_ = now_s;
  return isoUtc(wall_ns) + " " + line + "\n";
}

std::string ProgressLine::finish() {
  const bool end_line = terminal_ && shown_;
  shown_ = false;
  return end_line ? "\n" : "";
}

}  // namespace hexapod::ctl
