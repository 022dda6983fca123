#include "messages.hpp"

namespace hexapod::services {

namespace tj = hexapod::trajectory;
namespace tcs = hexapod::tcs;

namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

tj::UserPose userOf(const msg::UserPose& u) {
  tj::UserPose out;
  out.translation = vec(u.translation_m());
  out.rotation = vec(u.rotation_rad());
  return out;
}

void toMsg(const tj::UserPose& u, msg::UserPose& out) {
  out.translation_m(arr(u.translation));
  out.rotation_rad(arr(u.rotation));
}

/// Cut to an IDL bound without splitting a UTF-8 sequence.
std::string bounded(const std::string& s, std::size_t bound) {
  if (s.size() <= bound) return s;
  std::size_t n = bound;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

msg::HexapodState toMsg(tcs::PlannerState s) {
  return static_cast<msg::HexapodState>(static_cast<int>(s));
}

}  // namespace

void toMsg(const Pose& p, msg::PlatformPose& out) {
  const Pose c = p.canonical();
  out.position_m(arr(c.position));
  out.quaternion({c.rotation.w(), c.rotation.x(), c.rotation.y(), c.rotation.z()});
}

tcs::Command toCommand(const msg::HexapodCommand& c,
                       const std::function<double(std::uint64_t)>& wall_to_planner) {
  tcs::Command out;
  out.id = c.command_id();
  out.sender = c.sender().to_string();
  // The IDL enum and CommandKind have the same order; an out-of-range value stays a number.
  out.kind = static_cast<tcs::CommandKind>(static_cast<int>(c.kind()));
  if (c.valid_until_ns() != 0) {
    // Map by offset from now; a deadline so old that it maps before the planner's clock
    // started stays in the past.
    out.valid_until = std::max(wall_to_planner(c.valid_until_ns()), 1e-300);
  }
  out.target = userOf(c.target());
  out.pivot = vec(c.pivot_m());
  const auto& l = c.limits();
  out.limits.motion.translation = {l.translation_velocity_mps(), l.translation_acceleration_mps2(),
                                   l.translation_jerk_mps3()};
  out.limits.motion.rotation = {l.rotation_velocity_radps(), l.rotation_acceleration_radps2(),
                                l.rotation_jerk_radps3()};
  out.limits.workspace.translation_half_range = vec(l.workspace_translation_m());
  out.limits.workspace.max_rotation = l.workspace_rotation_rad();
  out.track_id = c.track_id();
  // A compensation switch whatever the kind (HexapodCommand.idl, CompensationSwitch).
  if (c.compensation() == msg::COMPENSATION_ON || c.compensation() == msg::COMPENSATION_OFF) {
    out.kind = tcs::CommandKind::SetCompensation;
    out.compensation_on = c.compensation() == msg::COMPENSATION_ON;
  }
  return out;
}

tcs::TrackSample toSample(const msg::TrackTarget& s, double planner_time) {
  return tcs::TrackSample{s.track_id(), s.seq(), planner_time, userOf(s.pose())};
}

msg::CommandAck toMsg(const tcs::Ack& a) {
  msg::CommandAck m;
  m.command_id(a.command_id);
  m.sender(bounded(a.sender, 32));
  const int r = static_cast<int>(a.result);  // same order as the IDL enum
  m.result(static_cast<msg::AckResult>(r));
  m.reason(bounded(a.reason, 255));
  m.planned_duration_s(a.plan.duration);
  m.planned_distance_m(a.plan.distance);
  m.planned_rotation_rad(a.plan.rotation);
  return m;
}

msg::HexapodEvent toMsg(const tcs::Event& e) {
  msg::HexapodEvent m;
  m.from_state(toMsg(e.from));
  m.to_state(toMsg(e.to));
  m.command_id(e.command_id);
  m.text(bounded(e.text, 255));
  return m;
}

void toMsg(const tcs::Status& s, msg::HexapodStatus& out) {
  out.state(toMsg(s.state));
  out.in_position(s.in_position);
  out.in_position_tolerance_m(s.tolerance_translation);
  out.in_position_tolerance_rad(s.tolerance_rotation);
  toMsg(s.target, out.target());
  toMsg(s.commanded, out.commanded());
  toMsg(s.estimated, out.estimated());
  out.estimate_valid(s.estimate_valid);
  toMsg(s.commanded_base, out.commanded_base());
  toMsg(s.estimated_base, out.estimated_base());
  out.pivot_m(arr(s.pivot));
  auto& l = out.limits();
  const auto& m = s.limits.motion;
  l.translation_velocity_mps(m.translation.velocity);
  l.translation_acceleration_mps2(m.translation.acceleration);
  l.translation_jerk_mps3(m.translation.jerk);
  l.rotation_velocity_radps(m.rotation.velocity);
  l.rotation_acceleration_radps2(m.rotation.acceleration);
  l.rotation_jerk_radps3(m.rotation.jerk);
  l.workspace_translation_m(arr(s.limits.workspace.translation_half_range));
  l.workspace_rotation_rad(s.limits.workspace.max_rotation);
  out.active_command_id(s.active_command_id);
  out.active_sender(bounded(s.active_sender, 32));
  out.fault_count(static_cast<std::uint32_t>(s.faults.size()));
  std::string f;
  for (const auto& x : s.faults) f += (f.empty() ? "" : "; ") + x;
  out.faults(bounded(f, 255));
  out.compensation_configured(s.compensation_configured);
  out.compensation_enabled(s.compensation_enabled);
  out.compensation_frozen(s.compensation_frozen);
  out.compensation_catching_up(s.compensation_catching_up);
  out.compensation().translation_m({s.compensation(0), s.compensation(1), s.compensation(2)});
  out.compensation().rotation_rad({s.compensation(3), s.compensation(4), s.compensation(5)});
}

}  // namespace hexapod::services
