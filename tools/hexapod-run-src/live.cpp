#include "live.hpp"

#include "hexapod/dds/pose_msg.hpp"
#include "hexapod/kinematics/pose.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <utility>

#include <unistd.h>

namespace hexapod::run {

namespace {

using dds::toPose;

ServiceState serviceState(msg::LifecycleState s) {
  switch (s) {
    case msg::STATE_STARTING:
      return ServiceState::Starting;
    case msg::STATE_STANDBY:
      return ServiceState::Standby;
    case msg::STATE_DISABLED:
      return ServiceState::Disabled;
    case msg::STATE_ENABLED:
      return ServiceState::Enabled;
    case msg::STATE_FAULT:
      return ServiceState::Fault;
    case msg::STATE_STOPPING:
      return ServiceState::Stopping;
  }
  return ServiceState::Unknown;
}

HexapodState hexapodState(msg::HexapodState s) {
  switch (s) {
    case msg::HEXAPOD_DISABLED:
      return HexapodState::Disabled;
    case msg::HEXAPOD_ENABLED_IDLE:
      return HexapodState::Idle;
    case msg::HEXAPOD_MOVING:
      return HexapodState::Moving;
    case msg::HEXAPOD_TRACKING:
      return HexapodState::Tracking;
    case msg::HEXAPOD_STOPPING:
      return HexapodState::Stopping;
    case msg::HEXAPOD_FAULT:
      return HexapodState::Fault;
  }
  return HexapodState::Unknown;
}

constexpr std::pair<const char*, const char*> kServices[] = {
    {"hexapod_sim", "sim"},       {"encoder_io", "encoder"},   {"state_estimator", "estimator"},
    {"controller", "controller"}, {"actuator_io", "actuator"}, {"trajectory_planner", "planner"}};

// As the log lines' (common/dds/src/logging.cpp): local time with milliseconds.
std::string wallStamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm local{};
  localtime_r(&secs, &local);
  char text[40];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &local);
  return fmt::format("{}.{:03d}", text, static_cast<int>(ms.count()));
}

void write(const std::string& text) {
  if (text.empty()) return;
  std::fputs(text.c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace

bool poseError(const dds::Monitor& m, double& um, double& urad) {
  const auto t = m.truth();
  const auto s = m.setpoint();
  if (!t || !s) return false;
  const Vector6d d = difference(toPose(t->pose()), toPose(s->pose()));
  um = 1e6 * d.head<3>().norm();
  urad = 1e6 * d.tail<3>().norm();
  return true;
}

Live::Live(dds::Node& node, const dds::Monitor& mon)
    : mon_(mon),
      writer_(isatty(fileno(stderr)) == 1),
      status_(node.reader<msg::HexapodStatus>(
          dds::topic::kHexapodStatus, dds::qos::kStatus,
          [this](const msg::HexapodStatus& s, const dds::fdds::SampleInfo&) {
            hexapod_ = hexapodState(s.state());
          })) {}

void Live::print(const std::string& step, double elapsed_s) {
  LiveStatus s;
  s.elapsed_s = elapsed_s;
  s.step = step;
  s.hexapod = hexapod_.load();
  const auto h = mon_.health();
  for (const auto& [name, shown] : kServices) {
    auto it = h.find(name);
    s.services.push_back(
        {shown, it == h.end() ? ServiceState::Unknown : serviceState(it->second.state())});
  }
  double um = NAN, urad = NAN;
  if (poseError(mon_, um, urad)) {
    s.error_um = um;
    s.error_urad = urad;
  }
  const auto stats = mon_.loopStats();
  s.loop_rate_hz = stats.loop_rate_hz;
  s.latency_p50_us = stats.latency.p50_us;
  s.latency_p99_us = stats.latency.p99_us;
  const auto cmd = mon_.command();
  s.actuators_in_force = cmd && cmd->mode() == msg::ACTUATOR_FORCE;
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  write(writer_.update(now, wallStamp(), formatLive(s)));
}

void Live::finish() { write(writer_.finish()); }

}  // namespace hexapod::run
