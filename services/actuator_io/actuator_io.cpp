#include "actuator_io.hpp"

#include "actuator_io.pb.h"
#include "hexapod/config/text_proto.hpp"
#include "hexapod/dds/arrival.hpp"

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
  // Every watchdog in the loop at most 5 ms (issue 13).
  f.where.check(m.command_timeout_ms() >= 1 && m.command_timeout_ms() <= 5, "command_timeout_ms",
                "must be within 1..5 ms");
  p.limits.command_timeout_s = 1e-3 * m.command_timeout_ms();
  auto& h = p.limits.health;
  h.period_s = m.period_s() == 0 ? 1e-3 : m.period_s();
  f.where.check(h.period_s >= 1e-4 && h.period_s <= 0.1, "period_s", "must be within 1e-4..0.1 s");
  h.servo_time_constant_s = m.servo_time_constant_s() == 0 ? 3e-4 : m.servo_time_constant_s();
  f.where.check(h.servo_time_constant_s > 0 && h.servo_time_constant_s <= 0.1,
                "servo_time_constant_s", "must be within 0..0.1 s");
  h.force_floor_n = m.force_tolerance_n() == 0 ? 300 : m.force_tolerance_n();
  f.where.check(h.force_floor_n > 0 && std::isfinite(h.force_floor_n), "force_tolerance_n",
                "must be > 0");
  h.force_relative = m.force_tolerance_relative() == 0 ? 0.05 : m.force_tolerance_relative();
  f.where.check(h.force_relative > 0 && h.force_relative < 0.5, "force_tolerance_relative",
                "must be within 0..0.5 (a drive at 50 % must trip)");
  p.limits.stall_fault_s = 1e-3 * (m.stall_fault_ms() == 0 ? 50 : m.stall_fault_ms());
  f.where.check(
      p.limits.stall_fault_s >= 2 * p.limits.command_timeout_s && p.limits.stall_fault_s <= 10,
      "stall_fault_ms", "must be within 2 command_timeout_ms..10000 ms");
  p.limits.lockstep = ctx.clock == dds::ClockMode::Lockstep;
  if (p.limits.lockstep) {
    // The simulator paces the loop, slower than real time on a loaded machine: the watchdog
    // on the wall clock gets the controller's lockstep_timeout (500 ms), else it would brake
    // between steps. No stall or silence is judged in lockstep.
    p.limits.command_timeout_s = 0.5;
    p.limits.stall_fault_s = std::max(p.limits.stall_fault_s, 2 * p.limits.command_timeout_s);
  }
  return p;
}

ActuatorIo::ActuatorIo(dds::Node& node, const dds::ServiceContext& ctx,
                       const ActuatorIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      driver_(makeActuatorDriver(params.driver, node)),
      cycle_(*driver_, params_.limits),
      out_(node.writer<msg::ActuatorFeedback>(dds::topic::kActuatorFeedback, dds::qos::kLoop)) {
  spdlog::info(
      "actuator_io: driver {}, force limit {} N, watchdog {} ms, servo lag {} ms, force "
      "tolerance {} N + {} |f|, stall fault {} ms, {}",
      driver_->name(), params.limits.force_limit_n, 1e3 * params.limits.command_timeout_s,
      1e3 * params.limits.health.servo_time_constant_s, params.limits.health.force_floor_n,
      params.limits.health.force_relative, 1e3 * params.limits.stall_fault_s,
      params.limits.lockstep ? "lockstep (sequence only)" : "real time");
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for commands");
  // The reader last: its listener writes to the driver, so everything it uses exists first.
  in_ = node.reader<msg::ActuatorCommand>(
      dds::topic::kActuatorCommand, dds::qos::kLoop,
      [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo& info) {
        onCommand(c, dds::writerId(info));
      });
}

ActuatorIo::~ActuatorIo() { stop(); }

void ActuatorIo::stop() {
  // Closed first: when run() sees the stop, no listener call is running or will run.
  gate_.close();  // waits for a command being written; none after this
  stop_.request();
}

namespace {
// Every age in actuator_io is on its own monotonic clock, never another process's stamp.
double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void ActuatorIo::onCommand(const msg::ActuatorCommand& c, std::uint64_t writer) {
  gate_.run([&] { apply(c, writer); });
}

void ActuatorIo::logChanges() {
  const dds::HealthStatus h = cycle_.health();
  health_.set(h.state, h.reason, h.error_code, h.text);
  if (cycle_.faultChanged()) {
    if (cycle_.output().latched())
      spdlog::error("actuator fault latched, brakes on: {}", h.text);
    else
      spdlog::info("actuator fault released (controller enabled, drives healthy)");
  }
}

void ActuatorIo::apply(const msg::ActuatorCommand& c, std::uint64_t writer) {
  const double now = nowS();
  const io::Refusal why = cycle_.apply(c, now, writer);
  ++commands_;
  if (why != io::Refusal::None) {
    // Counted always; a log line at most once a second (a flood must not flood the log).
    if (now - last_refusal_log_s_ >= 1.0) {
      spdlog::warn("command {} refused: {} ({} refused so far)", c.header().source_seq(),
                   io::toString(why), cycle_.output().refused());
      last_refusal_log_s_ = now;
    }
    health_.cycle(true);
    logChanges();
    if (cycle_.faultChanged()) out_->write(cycle_.feedback());
    return;
  }
  health_.cycle(false);
  logChanges();
  out_->write(cycle_.feedback());
}

void ActuatorIo::run() {
  // The watchdog must fire without commands: sleep until the newest command is `timeout` old
  // (each command moves that on), then every timeout while none comes.
  const auto timeout =
      std::chrono::nanoseconds(static_cast<long long>(params_.limits.command_timeout_s * 1e9));
  while (true) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    std::chrono::nanoseconds wait = timeout;
    gate_.run([&] {
      if (commands_ == 0) return;
      const double due = cycle_.output().lastCommandS() + params_.limits.command_timeout_s + 1e-4;
      const double left = due - nowS();
      // else stale already: repeat the brake every timeout
      if (left > 0) wait = std::chrono::nanoseconds(static_cast<long long>(left * 1e9));
    });
    if (stop_.waitFor(wait)) break;
    gate_.run([&] {
      if (!cycle_.watchdog(nowS())) return;
      logChanges();
      out_->write(cycle_.feedback());
    });
  }
  cycle_.brake();  // the gate is closed: no command is written any more
}

}  // namespace hexapod::services
