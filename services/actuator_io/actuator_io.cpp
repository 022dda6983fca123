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
  p.force_limit_n = m.force_limit_n();
  f.where.check(p.force_limit_n > 0 && std::isfinite(p.force_limit_n), "force_limit_n", "must be > 0");
  p.command_timeout_ms = m.command_timeout_ms();
  f.where.check(p.command_timeout_ms >= 1 && p.command_timeout_ms <= 1000, "command_timeout_ms",
                "must be within 1..1000 ms");
  return p;
}

bool toDemand(const ActuatorIoParams& p, const msg::ActuatorCommand& c, ActuatorDemand& d) {
  d.source_seq = c.header().source_seq();
  d.source_time_ns = c.header().source_time_ns();
  d.brake = c.mode() != msg::ACTUATOR_FORCE;
  bool finite = true;
  for (int n = 0; n < 6; ++n) {
    const double f = c.force_n()[n];
    finite = finite && std::isfinite(f);
    d.force_n[n] = std::isfinite(f) ? std::clamp(f, -p.force_limit_n, p.force_limit_n) : 0.0;
  }
  if (!finite) d.brake = true;
  return finite;
}

ActuatorIo::ActuatorIo(dds::Node& node, const dds::ServiceContext& ctx, const ActuatorIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz),
      driver_(makeActuatorDriver(params.driver, node)),
      in_(node.reader<msg::ActuatorCommand>(dds::topic::kActuatorCommand, dds::qos::kLoop,
                                            [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) { box_.put(c); })),
      out_(node.writer<msg::ActuatorFeedback>(dds::topic::kActuatorFeedback, dds::qos::kLoop)) {
  spdlog::info("actuator_io: driver {}, force limit {} N, watchdog {} ms", driver_->name(), params.force_limit_n,
               params.command_timeout_ms);
  health_.set(msg::STATE_STANDBY, 0, "waiting for commands");
}

void ActuatorIo::stop() {
  stop_.request();
  box_.interrupt();
}

void ActuatorIo::run() {
  std::uint64_t seen = 0;
  msg::ActuatorCommand cmd;
  msg::ActuatorFeedback fb;
  ActuatorDemand demand;  // brake until the first command
  const auto timeout = std::chrono::microseconds(static_cast<long long>(params_.command_timeout_ms * 1e3));
  while (!stop_.requested()) {
    const bool fresh = box_.waitNewer(seen, cmd, std::chrono::steady_clock::now() + timeout);
    if (stop_.requested()) break;
    if (fresh) {
      const bool ok = toDemand(params_, cmd, demand);
      if (!ok) spdlog::warn("non-finite force command: brake");
      health_.cycle(!ok);
      health_.set(demand.brake ? msg::STATE_DISABLED : msg::STATE_ENABLED);
    } else {
      demand.brake = true;  // watchdog: no command -> brakes on, repeated while stale
      health_.set(msg::STATE_STANDBY, 1, "no actuator command: brakes on");
    }
    driver_->write(demand);
    const ActuatorStatus st = driver_->status();
    fb.header().source_seq(demand.source_seq);
    fb.header().source_time_ns(demand.source_time_ns);
    fb.mode(demand.brake ? msg::ACTUATOR_BRAKE : msg::ACTUATOR_FORCE);
    fb.force_n(st.valid ? st.force_n : demand.force_n);
    fb.motor_position_m(st.motor_position_m);
    fb.saturated(st.saturated);
    fb.brake_engaged(st.valid ? st.brake_engaged : demand.brake);
    out_->write(fb);
  }
  demand.brake = true;
  driver_->write(demand);
}

}  // namespace hexapod::services
