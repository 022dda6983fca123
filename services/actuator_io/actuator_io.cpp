#include "actuator_io.hpp"

#include "actuator_io.pb.h"
#include "hexapod/config/text_proto.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace hexapod::services {

ActuatorIoParams loadActuatorIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::ActuatorIoConfig>(args.config_file);
  const auto& m = f.message;
  ctx = dds::resolveContext("actuator_io", args, m.common(), f.where);
  ActuatorIoParams p;
  p.driver = m.driver().empty() ? "sim" : m.driver();
  f.where.check(p.driver == "sim", "driver",
                "unknown driver \"" + p.driver + "\" (available: sim)");
  p.limits.force_limit_n = m.force_limit_n();
  f.where.check(p.limits.force_limit_n > 0 && std::isfinite(p.limits.force_limit_n),
                "force_limit_n", "must be > 0");
  f.where.check(m.command_timeout_ms() >= 1 && m.command_timeout_ms() <= 1000, "command_timeout_ms",
                "must be within 1..1000 ms");
  p.limits.command_timeout_s = 1e-3 * m.command_timeout_ms();
  return p;
}

ActuatorIo::ActuatorIo(dds::Node& node, const dds::ServiceContext& ctx,
                       const ActuatorIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz),
      driver_(makeActuatorDriver(params.driver, node)),
      cycle_(*driver_, params_.limits),
      out_(node.writer<msg::ActuatorFeedback>(dds::topic::kActuatorFeedback, dds::qos::kLoop)) {
  spdlog::info("actuator_io: driver {}, force limit {} N, watchdog {} ms", driver_->name(),
               params.limits.force_limit_n, 1e3 * params.limits.command_timeout_s);
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for commands");
  // The reader last: its listener writes to the driver, so everything it uses exists first.
  in_ = node.reader<msg::ActuatorCommand>(
      dds::topic::kActuatorCommand, dds::qos::kLoop,
      [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) { onCommand(c); });
}

ActuatorIo::~ActuatorIo() { stop(); }

void ActuatorIo::stop() {
  // Closed first: when run() sees the stop, no listener call is running or will run.
  gate_.close();  // waits for a command being written; none after this
  stop_.request();
}

namespace {
double nowS() { return static_cast<double>(dds::wallNs()) * 1e-9; }
}  // namespace

void ActuatorIo::onCommand(const msg::ActuatorCommand& c) {
  gate_.run([&] { apply(c); });
}

void ActuatorIo::apply(const msg::ActuatorCommand& c) {
  const bool ok = cycle_.apply(c, nowS());
  ++commands_;
  last_command_ = std::chrono::steady_clock::now();
  if (!ok) spdlog::warn("non-finite force command: brake");
  health_.cycle(!ok);
  const dds::HealthStatus h = cycle_.health();
  health_.set(h.state, h.reason, h.error_code, h.text);
  out_->write(cycle_.feedback());
}

void ActuatorIo::run() {
  // The watchdog must fire without commands: sleep until the newest command is `timeout` old
  // (each command moves that on), then every timeout while none comes.
  const auto timeout =
      std::chrono::nanoseconds(static_cast<long long>(params_.limits.command_timeout_s * 1e9));
  while (true) {
    std::chrono::nanoseconds wait = timeout;
    gate_.run([&] {
      if (commands_ == 0) return;
      const auto due = last_command_ + timeout + std::chrono::microseconds(100);
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
          due - std::chrono::steady_clock::now());
      if (left.count() > 0) wait = left;  // else stale already: repeat the brake every timeout
    });
    if (stop_.waitFor(wait)) break;
    gate_.run([&] {
      if (!cycle_.watchdog(nowS())) return;
      const dds::HealthStatus h = cycle_.health();
      health_.set(h.state, h.reason, h.error_code, h.text);
      out_->write(cycle_.feedback());
    });
  }
  cycle_.brake();  // the gate is closed: no command is written any more
}

}  // namespace hexapod::services
