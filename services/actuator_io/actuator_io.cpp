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
  f.where.check(p.driver == "sim", "driver", "unknown driver \"" + p.driver + "\" (available: sim)");
  p.limits.force_limit_n = m.force_limit_n();
  f.where.check(p.limits.force_limit_n > 0 && std::isfinite(p.limits.force_limit_n), "force_limit_n", "must be > 0");
  f.where.check(m.command_timeout_ms() >= 1 && m.command_timeout_ms() <= 1000, "command_timeout_ms",
                "must be within 1..1000 ms");
  p.limits.command_timeout_s = 1e-3 * m.command_timeout_ms();
  return p;
}

ActuatorIo::ActuatorIo(dds::Node& node, const dds::ServiceContext& ctx, const ActuatorIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz),
      driver_(makeActuatorDriver(params.driver, node)),
      in_(node.reader<msg::ActuatorCommand>(dds::topic::kActuatorCommand, dds::qos::kLoop,
                                            [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) { box_.put(c); })),
      out_(node.writer<msg::ActuatorFeedback>(dds::topic::kActuatorFeedback, dds::qos::kLoop)) {
  spdlog::info("actuator_io: driver {}, force limit {} N, watchdog {} ms", driver_->name(),
               params.limits.force_limit_n, 1e3 * params.limits.command_timeout_s);
  health_.set(msg::STATE_STANDBY, 0, "waiting for commands");
}

void ActuatorIo::stop() {
  stop_.request();
  box_.interrupt();
}

void ActuatorIo::run() {
  io::ActuatorOutput output(*driver_, params_.limits);
  std::uint64_t seen = 0;
  msg::ActuatorCommand cmd;
  msg::ActuatorFeedback fb;
  io::ActuatorRequest req;
  // Wake at least every timeout: the watchdog must fire without commands.
  const auto timeout = std::chrono::nanoseconds(static_cast<long long>(params_.limits.command_timeout_s * 1e9));
  auto now_s = [] { return static_cast<double>(dds::wallNs()) * 1e-9; };
  while (!stop_.requested()) {
    const bool fresh = box_.waitNewer(seen, cmd, std::chrono::steady_clock::now() + timeout);
    if (stop_.requested()) break;
    if (fresh) {
      req.source_seq = cmd.header().source_seq();
      req.source_time_ns = cmd.header().source_time_ns();
      req.force_mode = cmd.mode() == msg::ACTUATOR_FORCE;
      req.force_n = cmd.force_n();
      const bool ok = output.command(req, now_s());
      if (!ok) spdlog::warn("non-finite force command: brake");
      health_.cycle(!ok);
      health_.set(output.demand().brake ? msg::STATE_DISABLED : msg::STATE_ENABLED);
    } else if (output.watchdog(now_s())) {
      health_.set(msg::STATE_STANDBY, 1, "no actuator command: brakes on");
    } else {
      continue;  // woke early, nothing new, not stale yet
    }
    const io::ActuatorDemand& demand = output.demand();
    const io::ActuatorStatus st = driver_->status();
    fb.header().source_seq(demand.source_seq);
    fb.header().source_time_ns(demand.source_time_ns);
    fb.mode(demand.brake ? msg::ACTUATOR_BRAKE : msg::ACTUATOR_FORCE);
    fb.force_n(st.valid ? st.force_n : demand.force_n);
    fb.motor_position_m(st.motor_position_m);
    fb.saturated(st.saturated);
    fb.brake_engaged(st.valid ? st.brake_engaged : demand.brake);
    out_->write(fb);
  }
  output.brake();
}

}  // namespace hexapod::services
