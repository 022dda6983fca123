#include "console_core.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace hexapod::console {

using dds::toPose;

namespace {

// nlohmann writes NaN / inf as null: a broken sample does not break the page's parser.
Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

template <class A>
Json arr(const A& a) {
  Json j = Json::array();
  for (const auto& v : a) j.push_back(v);
  return j;
}

double secondsBetween(std::uint64_t later_ns, std::uint64_t earlier_ns) {
  if (earlier_ns == 0) return NAN;
  return 1e-9 * (static_cast<double>(later_ns) - static_cast<double>(earlier_ns));
}

const char* channelName(msg::ChannelStatus s) {
  switch (s) {
    case msg::CHANNEL_OK:
      return "OK";
    case msg::CHANNEL_OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case msg::CHANNEL_RATE_EXCEEDED:
      return "RATE_EXCEEDED";
    case msg::CHANNEL_DEVICE_ERROR:
      return "DEVICE_ERROR";
    case msg::CHANNEL_STALE:
      return "STALE";
    case msg::CHANNEL_NOT_FINITE:
      return "NOT_FINITE";
  }
  return "UNKNOWN";
}

Json limitsJson(const msg::MotionLimits& l) {
  return Json{{"translation_velocity_mps", l.translation_velocity_mps()},
              {"rotation_velocity_radps", l.rotation_velocity_radps()},
              {"workspace_translation_m", arr(l.workspace_translation_m())},
              {"workspace_rotation_rad", l.workspace_rotation_rad()}};
}

Json ackJson(const AckEntry& e) {
  return Json{{"n", e.n},
              {"command_id", std::to_string(e.ack.command_id())},  // 64 bits: JS numbers are not
              {"kind", kindName(e.kind)},
              {"result", resultName(e.ack.result())},
              {"reason", e.ack.reason().to_string()},
              {"planned_duration_s", e.ack.planned_duration_s()},
              {"planned_distance_m", e.ack.planned_distance_m()},
              {"planned_rotation_rad", e.ack.planned_rotation_rad()}};
}

double number(const Json& obj, const char* key, double limit, const char* unit) {
  if (!obj.contains(key)) return 0;
  const Json& v = obj.at(key);
  if (!v.is_number())
    throw CommandError(std::string("target.") + key + ": must be a number (" + unit + ")");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw CommandError(std::string("target.") + key + ": must be finite");
  if (std::abs(d) > limit)
    throw CommandError(std::string("target.") + key + ": " + std::to_string(d) + " " + unit +
                       " is not a pose of any hexapod");
  return d;
}

}  // namespace

const char* stateName(msg::HexapodState s) {
  switch (s) {
    case msg::HEXAPOD_DISABLED:
      return "HEXAPOD_DISABLED";
    case msg::HEXAPOD_ENABLED_IDLE:
      return "HEXAPOD_ENABLED_IDLE";
    case msg::HEXAPOD_MOVING:
      return "HEXAPOD_MOVING";
    case msg::HEXAPOD_TRACKING:
      return "HEXAPOD_TRACKING";
    case msg::HEXAPOD_STOPPING:
      return "HEXAPOD_STOPPING";
    case msg::HEXAPOD_FAULT:
      return "HEXAPOD_FAULT";
  }
  return "UNKNOWN";
}

const char* resultName(msg::AckResult r) {
  switch (r) {
    case msg::ACK_ACCEPTED:
      return "ACK_ACCEPTED";
    case msg::ACK_IN_PROGRESS:
      return "ACK_IN_PROGRESS";
    case msg::ACK_COMPLETED:
      return "ACK_COMPLETED";
    case msg::ACK_REJECTED:
      return "ACK_REJECTED";
    case msg::ACK_FAILED:
      return "ACK_FAILED";
    case msg::ACK_UNAUTHORIZED:
      return "ACK_UNAUTHORIZED";
  }
  return "UNKNOWN";
}

const char* kindName(msg::CommandKind k) {
  switch (k) {
    case msg::CMD_ENABLE:
      return "CMD_ENABLE";
    case msg::CMD_DISABLE:
      return "CMD_DISABLE";
    case msg::CMD_MOVE_ABSOLUTE:
      return "CMD_MOVE_ABSOLUTE";
    case msg::CMD_MOVE_RELATIVE:
      return "CMD_MOVE_RELATIVE";
    case msg::CMD_HOME:
      return "CMD_HOME";
    case msg::CMD_STOP:
      return "CMD_STOP";
    case msg::CMD_ABORT:
      return "CMD_ABORT";
    case msg::CMD_CLEAR_FAULT:
      return "CMD_CLEAR_FAULT";
    case msg::CMD_SET_PIVOT:
      return "CMD_SET_PIVOT";
    case msg::CMD_SET_LIMITS:
      return "CMD_SET_LIMITS";
    case msg::CMD_TRACK:
      return "CMD_TRACK";
  }
  return "UNKNOWN";
}

const char* lifecycleName(msg::LifecycleState s) {
  switch (s) {
    case msg::STATE_STARTING:
      return "STATE_STARTING";
    case msg::STATE_STANDBY:
      return "STATE_STANDBY";
    case msg::STATE_DISABLED:
      return "STATE_DISABLED";
    case msg::STATE_ENABLED:
      return "STATE_ENABLED";
    case msg::STATE_FAULT:
      return "STATE_FAULT";
    case msg::STATE_STOPPING:
      return "STATE_STOPPING";
  }
  return "UNKNOWN";
}

void Latest::addAck(const msg::CommandAck& a, msg::CommandKind kind, std::uint64_t recv_ns) {
  acks.push_back(AckEntry{next_ack_n++, a, kind, recv_ns});
  while (acks.size() > kMaxAcks) acks.pop_front();
}

void Latest::addEvent(const msg::HexapodEvent& e) {
  events.push_back(e);
  while (events.size() > kMaxEvents) events.pop_front();
}

void Latest::addLatency(const msg::ActuatorCommand& c, std::uint64_t recv_ns) {
  const std::uint64_t src = c.header().source_time_ns();
  if (src == 0 || recv_ns < src) return;
  latency_us = 1e-3 * static_cast<double>(recv_ns - src);
  latency_max_us = std::max(latency_max_us, latency_us);
}

Json userPoseJson(const trajectory::UserPose& u) {
  return Json{{"x_um", kUm * u.translation.x()},       {"y_um", kUm * u.translation.y()},
              {"z_um", kUm * u.translation.z()},       {"rx_arcsec", kArcsec * u.rotation.x()},
              {"ry_arcsec", kArcsec * u.rotation.y()}, {"rz_arcsec", kArcsec * u.rotation.z()}};
}

Json userPoseJson(const msg::UserPose& u) {
  trajectory::UserPose p;
  p.translation = Eigen::Vector3d(u.translation_m()[0], u.translation_m()[1], u.translation_m()[2]);
  p.rotation = Eigen::Vector3d(u.rotation_rad()[0], u.rotation_rad()[1], u.rotation_rad()[2]);
  return userPoseJson(p);
}

Json basePoseJson(const msg::PlatformPose& p) {
  return Json{{"position_m", arr(p.position_m())}, {"quaternion", arr(p.quaternion())}};
}

Json geometryJson(const HexapodGeometry& g) {
  auto points = [](const Points6& pts) {
    Json j = Json::array();
    for (const auto& p : pts) j.push_back(vec(p));
    return j;
  };
  return Json{
      {"name", g.name},
      {"actuators",
       {{"base", points(g.actuators.base)}, {"platform", points(g.actuators.platform)}}},
      {"sensors",
       {{"base", points(g.sensors.legs.base)}, {"platform", points(g.sensors.legs.platform)}}},
      {"home",
       {{"position_m", vec(g.home.position)},
        {"quaternion", Json::array({g.home.rotation.w(), g.home.rotation.x(), g.home.rotation.y(),
                                    g.home.rotation.z()})}}},
      {"pivot_m", vec(g.pivot)},
      {"workspace",
       {{"translation_half_range_m", vec(g.workspace.translation_half_range)},
        {"max_rotation_rad", g.workspace.max_rotation}}},
      {"sensor_stroke_m", Json::array({g.limits.sensors.min_length, g.limits.sensors.max_length})},
      {"actuator_stroke_m",
       Json::array({g.limits.actuators.min_length, g.limits.actuators.max_length})}};
}

Json buildFrame(const Latest& l, const HexapodGeometry& geometry, std::uint64_t seq,
                std::uint64_t now_ns, double health_stale_s) {
  Json f{{"type", "frame"}, {"seq", seq}, {"time_ns", now_ns}};
  Eigen::Vector3d pivot = geometry.pivot;
  if (l.status) {
    const auto& p = l.status->pivot_m();
    pivot = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (l.state) {
    const auto& s = *l.state;
    Json pose{{"valid", s.valid()},
              {"source_time_ns", s.header().source_time_ns()},
              {"publish_time_ns", s.header().publish_time_ns()},
              {"recv_time_ns", l.state_recv_ns},
              {"residual_m", s.residual_m()},
              {"condition", s.condition()},
              {"reason", s.reason().to_string()},
              {"base", basePoseJson(s.pose())}};
    try {
      const trajectory::UserFrame frame(geometry.home, pivot);
      pose["user"] = userPoseJson(frame.fromBase(toPose(s.pose()).canonical()));
    } catch (const std::exception&) {
      pose["user"] = nullptr;  // a non-finite pivot in a broken status
    }
    f["pose"] = std::move(pose);
    if (l.setpoint) {
      const Pose sp = toPose(l.setpoint->pose());
      const Pose est = toPose(s.pose());
      f["pose_error"] = Json{{"translation_um", kUm * (sp.position - est.position).norm()},
                             {"rotation_arcsec", kArcsec * rotationDistance(sp, est)},
                             {"enabled", l.setpoint->enable()}};
    }
  }
  if (l.status) {
    const auto& s = *l.status;
    f["status"] = Json{{"state", stateName(s.state())},
                       {"in_position", s.in_position()},
                       {"estimate_valid", s.estimate_valid()},
                       {"target", userPoseJson(s.target())},
                       {"commanded", userPoseJson(s.commanded())},
                       {"estimated", userPoseJson(s.estimated())},
                       {"limits", limitsJson(s.limits())},
                       {"active_command_id", std::to_string(s.active_command_id())},
                       {"active_sender", s.active_sender().to_string()},
                       {"fault_count", s.fault_count()},
                       {"faults", s.faults().to_string()},
                       {"age_s", secondsBetween(now_ns, l.status_recv_ns)}};
  }
  if (l.truth) {
    Json t{{"base", basePoseJson(l.truth->pose())}};
    try {
      const trajectory::UserFrame frame(geometry.home, pivot);
      t["user"] = userPoseJson(frame.fromBase(toPose(l.truth->pose()).canonical()));
    } catch (const std::exception&) {
      t["user"] = nullptr;
    }
    f["truth"] = std::move(t);
  }
  if (l.sensors) {
    Json st = Json::array();
    for (auto c : l.sensors->status()) st.push_back(channelName(c));
    f["sensors"] = Json{{"length_m", arr(l.sensors->length_m())},
                        {"status", std::move(st)},
                        {"all_ok", l.sensors->all_ok()}};
  }
  if (l.feedback) {
    const auto& a = *l.feedback;
    f["actuators"] = Json{{"mode", a.mode() == msg::ACTUATOR_FORCE ? "FORCE" : "BRAKE"},
                          {"force_n", arr(a.force_n())},
                          {"motor_position_m", arr(a.motor_position_m())},
                          {"saturated", arr(a.saturated())},
                          {"brake_engaged", a.brake_engaged()},
                          {"fault_code", a.fault_code()},
                          {"fault_channel", a.fault_channel()}};
  }
  if (l.command) {
    f["command"] = Json{{"mode", l.command->mode() == msg::ACTUATOR_FORCE ? "FORCE" : "BRAKE"},
                        {"force_n", arr(l.command->force_n())},
                        {"fault_code", l.command->fault_code()},
                        {"input_stale", l.command->input_stale()}};
  }
  f["latency_us"] = Json{{"last", l.latency_us}, {"max", l.latency_max_us}};
  Json health = Json::array();
  for (const auto& [name, e] : l.health) {
    const double age = secondsBetween(now_ns, e.recv_ns);
    health.push_back(Json{{"service", name},
                          {"state", lifecycleName(e.health.state())},
                          {"text", e.health.text().to_string()},
                          {"error_code", e.health.error_code()},
                          {"loop_rate_hz", e.health.loop_rate_hz()},
                          {"overruns", e.health.overruns()},
                          {"age_s", age},
                          {"stale", !(age <= health_stale_s)}});
  }
  f["health"] = std::move(health);
  Json acks = Json::array();
  for (const auto& a : l.acks) acks.push_back(ackJson(a));
  f["acks"] = std::move(acks);
  Json events = Json::array();
  for (const auto& e : l.events)
    events.push_back(Json{{"seq", e.seq()},
                          {"time_ns", e.time_ns()},
                          {"from", stateName(e.from_state())},
                          {"to", stateName(e.to_state())},
                          {"text", e.text().to_string()}});
  f["events"] = std::move(events);
  return f;
}

Decimator::Decimator(double rate_hz) {
  if (!(rate_hz > 0 && rate_hz <= 1000))
    throw std::invalid_argument("stream rate must be within (0, 1000] Hz");
  period_ = 1.0 / rate_hz;
}

bool Decimator::due(double now_s) {
  if (next_ < 0) {
    next_ = now_s + period_;
    return true;
  }
  if (now_s < next_) return false;
  next_ += period_;
  if (next_ <= now_s) next_ = now_s + period_;  // a stall: start again, no burst
  return true;
}

std::string makeToken() {
  std::random_device rd;  // /dev/urandom on Linux
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t v = rd();
    for (int k = 0; k < 8; ++k, v >>= 4) t.push_back(hex[v & 0xf]);
  }
  return t;
}

bool tokenEquals(std::string_view a, std::string_view b) {
  if (a.empty() || b.empty()) return false;
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

std::string_view targetPath(std::string_view target) {
  const auto q = target.find('?');
  return q == std::string_view::npos ? target : target.substr(0, q);
}

std::optional<std::string> queryParam(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return std::nullopt;
  std::string_view rest = target.substr(q + 1);
  auto decode = [](std::string_view s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
      auto hexval = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
      };
      if (s[i] == '+') {
        out.push_back(' ');
      } else if (s[i] == '%' && i + 2 < s.size() && hexval(s[i + 1]) >= 0 &&
                 hexval(s[i + 2]) >= 0) {
        out.push_back(static_cast<char>(hexval(s[i + 1]) * 16 + hexval(s[i + 2])));
        i += 2;
      } else {
        out.push_back(s[i]);
      }
    }
    return out;
  };
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const auto eq = pair.find('=');
    if (decode(pair.substr(0, eq)) == key)
      return eq == std::string_view::npos ? std::string() : decode(pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return std::nullopt;
}

std::string consoleUrl(const std::string& host, int port, const std::string& token) {
  return "http://" + host + ":" + std::to_string(port) + "/?token=" + token;
}

msg::HexapodCommand parseCommand(const Json& j, std::uint64_t now_ns, double valid_for_s) {
  if (!j.is_object()) throw CommandError("a command must be a JSON object");
  if (!j.contains("kind") || !j.at("kind").is_string())
    throw CommandError("kind: missing (enable, disable, move, home, stop, abort or clear_fault)");
  const std::string kind = j.at("kind").get<std::string>();
  msg::HexapodCommand c;
  if (kind == "enable") {
    c.kind(msg::CMD_ENABLE);
  } else if (kind == "disable") {
    c.kind(msg::CMD_DISABLE);
  } else if (kind == "home") {
    c.kind(msg::CMD_HOME);
  } else if (kind == "stop") {
    c.kind(msg::CMD_STOP);
  } else if (kind == "abort") {
    c.kind(msg::CMD_ABORT);
  } else if (kind == "clear_fault") {
    c.kind(msg::CMD_CLEAR_FAULT);
  } else if (kind == "move") {
    bool relative = false;
    if (j.contains("relative")) {
      if (!j.at("relative").is_boolean()) throw CommandError("relative: must be true or false");
      relative = j.at("relative").get<bool>();
    }
    c.kind(relative ? msg::CMD_MOVE_RELATIVE : msg::CMD_MOVE_ABSOLUTE);
    if (!j.contains("target") || !j.at("target").is_object())
      throw CommandError("target: missing (x_um ... rz_arcsec)");
    const Json& t = j.at("target");
    for (const auto& [key, value] : t.items()) {
      static const std::array<const char*, 6> known = {"x_um",      "y_um",      "z_um",
                                                       "rx_arcsec", "ry_arcsec", "rz_arcsec"};
      if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) ==
          known.end())
        throw CommandError("target." + key +
                           ": unknown axis (x_um, y_um, z_um, rx_arcsec, ry_arcsec, rz_arcsec)");
      (void)value;
    }
    constexpr double kMaxUm = 10 * kUm;                // 10 m
    constexpr double kMaxArcsec = 2 * M_PI * kArcsec;  // a full turn
    c.target().translation_m({number(t, "x_um", kMaxUm, "um") / kUm,
                              number(t, "y_um", kMaxUm, "um") / kUm,
                              number(t, "z_um", kMaxUm, "um") / kUm});
    c.target().rotation_rad({number(t, "rx_arcsec", kMaxArcsec, "arcsec") / kArcsec,
                             number(t, "ry_arcsec", kMaxArcsec, "arcsec") / kArcsec,
                             number(t, "rz_arcsec", kMaxArcsec, "arcsec") / kArcsec});
  } else {
    throw CommandError("kind: unknown '" + kind +
                       "' (enable, disable, move, home, stop, abort or clear_fault)");
  }
  c.send_time_ns(now_ns);
  if (valid_for_s > 0) c.valid_until_ns(now_ns + static_cast<std::uint64_t>(valid_for_s * 1e9));
  return c;
}

msg::HexapodCommand parseCommandText(std::string_view text, std::uint64_t now_ns,
                                     double valid_for_s) {
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded()) throw CommandError("not JSON");
  return parseCommand(j, now_ns, valid_for_s);
}

Json refusalJson(std::string_view kind, std::string_view reason) {
  return Json{{"type", "refused"}, {"kind", kind}, {"result", "REFUSED"}, {"reason", reason}};
}

}  // namespace hexapod::console
