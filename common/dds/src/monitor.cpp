#include "hexapod/dds/monitor.hpp"

#include "hexapod/dds/service.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

namespace hexapod::dds {

LatencySummary summarize(std::vector<double> v) {
  LatencySummary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
  };
  s.p50_us = rank(0.5);
  s.p99_us = rank(0.99);
  s.max_us = v.back();
  return s;
}

struct Monitor::Impl {
  Node& node;
  std::chrono::nanoseconds period;
  mutable std::mutex m;
  std::optional<msg::SensorLengths> sensors;
  std::optional<msg::PlatformState> state;
  std::optional<msg::Setpoint> setpoint;
  std::optional<msg::ActuatorCommand> command;
  std::optional<msg::SimTruth> truth;
  std::map<std::string, msg::Health> health;
  std::vector<msg::CommandAck> acks;
  std::uint64_t last_state_recv = 0;
  // statistics window
  std::uint64_t window_start = 0, cycles = 0, commands = 0, in_time = 0;
  std::vector<double> latency_us, hop_us;
  bool record = false;
  std::vector<CommandRecord> records;
  std::uint64_t next_id = 1;
  std::string sender;

  std::unique_ptr<Reader<msg::SensorLengths>> r_sensors;
  std::unique_ptr<Reader<msg::PlatformState>> r_state;
  std::unique_ptr<Reader<msg::Setpoint>> r_setpoint;
  std::unique_ptr<Reader<msg::ActuatorCommand>> r_command;
  std::unique_ptr<Reader<msg::SimTruth>> r_truth;
  std::vector<std::unique_ptr<Reader<msg::Health>>> r_health;
  std::unique_ptr<Reader<msg::CommandAck>> r_ack;
  std::unique_ptr<Writer<msg::HexapodCommand>> w_move;

  explicit Impl(Node& n, std::chrono::nanoseconds p) : node(n), period(p) {
    latency_us.reserve(1 << 17);
    hop_us.reserve(1 << 17);
    sender = node.options().name + "-" + std::to_string(getpid());
    window_start = wallNs();
    r_sensors = node.reader<msg::SensorLengths>(
        topic::kSensorLengths, qos::kMonitor,
        [this](const msg::SensorLengths& s, const fdds::SampleInfo&) {
          const auto now = wallNs();
          std::lock_guard<std::mutex> l(m);
          sensors = s;
          ++cycles;
          hop_us.push_back(
              static_cast<double>(static_cast<std::int64_t>(now - s.header().publish_time_ns())) *
              1e-3);
        });
    r_state = node.reader<msg::PlatformState>(
        topic::kPlatformState, qos::kMonitor,
        [this](const msg::PlatformState& s, const fdds::SampleInfo&) {
          const auto now = wallNs();
          std::lock_guard<std::mutex> l(m);
          state = s;
          last_state_recv = now;
        });
    r_setpoint = node.reader<msg::Setpoint>(
        topic::kSetpoint, qos::kMonitor, [this](const msg::Setpoint& s, const fdds::SampleInfo&) {
          std::lock_guard<std::mutex> l(m);
          setpoint = s;
        });
    r_command = node.reader<msg::ActuatorCommand>(
        topic::kActuatorCommand, qos::kMonitor,
        [this](const msg::ActuatorCommand& c, const fdds::SampleInfo&) {
          const auto now = wallNs();
          std::lock_guard<std::mutex> l(m);
          command = c;
          const auto src = c.header().source_time_ns();
          const double lat_ns = static_cast<double>(static_cast<std::int64_t>(now - src));
          ++commands;
          if (src >= window_start) {
            latency_us.push_back(lat_ns * 1e-3);
            if (lat_ns <= static_cast<double>(period.count())) ++in_time;
          }
          if (record)
            records.push_back(CommandRecord{now, c.header().publish_time_ns(), src,
                                            c.header().source_seq(),
                                            c.mode() == msg::ACTUATOR_FORCE, c.fault_code()});
        });
    r_truth = node.reader<msg::SimTruth>(topic::kSimTruth, qos::kMonitor,
                                         [this](const msg::SimTruth& t, const fdds::SampleInfo&) {
                                           std::lock_guard<std::mutex> l(m);
                                           truth = t;
                                         });
    r_health =
        healthReaders(node, qos::kHealth, [this](const msg::Health& h, const fdds::SampleInfo&) {
          std::lock_guard<std::mutex> l(m);
          health[h.service().to_string()] = h;
        });
    r_ack = node.reader<msg::CommandAck>(topic::kCommandAck, qos::kCommand,
                                         [this](const msg::CommandAck& a, const fdds::SampleInfo&) {
                                           std::lock_guard<std::mutex> l(m);
                                           if (a.sender().to_string() == sender) acks.push_back(a);
                                         });
    w_move = node.writer<msg::HexapodCommand>(topic::kHexapodCommand, qos::kCommand);
  }
};

Monitor::Monitor(Node& node, std::chrono::nanoseconds period)
    : impl_(std::make_unique<Impl>(node, period)) {}
Monitor::~Monitor() = default;

void Monitor::resetStats() {
  std::lock_guard<std::mutex> l(impl_->m);
  impl_->window_start = wallNs();
  impl_->cycles = impl_->commands = impl_->in_time = 0;
  impl_->latency_us.clear();
  impl_->hop_us.clear();
}

LoopStats Monitor::loopStats() const {
  std::vector<double> lat, hop;
  LoopStats s;
  {
    std::lock_guard<std::mutex> l(impl_->m);
    lat = impl_->latency_us;
    hop = impl_->hop_us;
    s.cycles = impl_->cycles;
    s.commands = impl_->commands;
    s.in_time = impl_->in_time;
    s.window_s = static_cast<double>(wallNs() - impl_->window_start) * 1e-9;
  }
  s.latency = summarize(std::move(lat));
  s.raw_hop = summarize(std::move(hop));
  s.loop_rate_hz = s.window_s > 0 ? static_cast<double>(s.cycles) / s.window_s : 0;
  return s;
}

void Monitor::recordCommands(bool on) {
  std::lock_guard<std::mutex> l(impl_->m);
  impl_->record = on;
}
std::vector<CommandRecord> Monitor::commands() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->records;
}

#define HEXAPOD_MONITOR_GET(T, name)         \
  std::optional<T> Monitor::name() const {   \
    std::lock_guard<std::mutex> l(impl_->m); \
    return impl_->name;                      \
  }
HEXAPOD_MONITOR_GET(msg::SensorLengths, sensors)
HEXAPOD_MONITOR_GET(msg::PlatformState, state)
HEXAPOD_MONITOR_GET(msg::Setpoint, setpoint)
HEXAPOD_MONITOR_GET(msg::ActuatorCommand, command)
HEXAPOD_MONITOR_GET(msg::SimTruth, truth)
#undef HEXAPOD_MONITOR_GET

std::map<std::string, msg::Health> Monitor::health() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->health;
}

std::uint64_t Monitor::lastStateRecvNs() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->last_state_recv;
}

std::uint64_t Monitor::send(msg::HexapodCommand cmd) {
  std::uint64_t id;
  {
    std::lock_guard<std::mutex> l(impl_->m);
    id = impl_->next_id++;
  }
  cmd.command_id(id);
  cmd.sender(impl_->sender);
  impl_->w_move->write(cmd);
  return id;
}

bool Monitor::waitAck(std::uint64_t id, std::initializer_list<msg::AckResult> results,
                      std::chrono::milliseconds timeout, msg::CommandAck* out) {
  return waitUntil(
      [&] {
        std::lock_guard<std::mutex> l(impl_->m);
        for (const auto& a : impl_->acks) {
          if (a.command_id() != id) continue;
          for (auto r : results)
            if (a.result() == r) {
              if (out) *out = a;
              return true;
            }
          if (a.result() == msg::ACK_REJECTED || a.result() == msg::ACK_FAILED ||
              a.result() == msg::ACK_UNAUTHORIZED) {
            if (out) *out = a;
            return true;  // final, whatever was asked for
          }
        }
        return false;
      },
      timeout);
}

bool Monitor::waitReady(const std::vector<std::string>& services,
                        std::chrono::milliseconds timeout) {
  return waitUntil(
      [&] {
        std::lock_guard<std::mutex> l(impl_->m);
        for (const auto& s : services)
          if (!impl_->health.count(s)) return false;
        return impl_->state.has_value() && impl_->setpoint.has_value() &&
               impl_->command.has_value() && impl_->w_move->matched() > 0;
      },
      timeout);
}

}  // namespace hexapod::dds
