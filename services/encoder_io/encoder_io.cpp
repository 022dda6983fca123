#include "encoder_io.hpp"

#include "encoder_io.pb.h"
#include "hexapod/config/geometry_config.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

namespace hexapod::services {

static_assert(static_cast<int>(msg::CHANNEL_OUT_OF_RANGE) ==
                      static_cast<int>(io::ChannelStatus::OutOfRange) &&
                  static_cast<int>(msg::CHANNEL_RATE_EXCEEDED) ==
                      static_cast<int>(io::ChannelStatus::RateExceeded) &&
                  static_cast<int>(msg::CHANNEL_DEVICE_ERROR) ==
                      static_cast<int>(io::ChannelStatus::DeviceError) &&
                  static_cast<int>(msg::CHANNEL_STALE) ==
                      static_cast<int>(io::ChannelStatus::Stale) &&
                  static_cast<int>(msg::CHANNEL_NOT_FINITE) ==
                      static_cast<int>(io::ChannelStatus::NotFinite),
              "io::ChannelStatus mirrors msg::ChannelStatus");

EncoderIoParams loadEncoderIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::EncoderIoConfig>(args.config_file);
  const auto& m = f.message;
  ctx = dds::resolveContext("encoder_io", args, m.common(), f.where);
  EncoderIoParams p;
  auto& l = p.limits;
  p.driver = m.driver().empty() ? "sim" : m.driver();
  f.where.check(p.driver == "sim", "driver",
                "unknown driver \"" + p.driver + "\" (available: sim)");
  l.min_length_m = m.min_length_m();
  l.max_length_m = m.max_length_m();
  if (l.min_length_m == 0 && l.max_length_m == 0) {
    f.where.check(!m.geometry_file().empty(), "geometry_file",
                  "missing (needed for the sensor range)");
    const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
    l.min_length_m = g.limits.sensors.min_length;
    l.max_length_m = g.limits.sensors.max_length;
  }
  f.where.check(l.min_length_m > 0 && l.max_length_m > l.min_length_m, "max_length_m",
                "need 0 < min_length_m < max_length_m");
  l.max_rate_m_per_s = m.max_rate_m_per_s();
  f.where.check(l.max_rate_m_per_s > 0 && std::isfinite(l.max_rate_m_per_s), "max_rate_m_per_s",
                "must be > 0");
  l.period_s = m.period_s() == 0 ? 1e-3 : m.period_s();
  f.where.check(l.period_s >= 1e-5 && l.period_s <= 0.1, "period_s", "must be within 1e-5..0.1 s");
  l.status_error_mask = m.status_error_mask() == 0 ? 0xFFFFFFFFu : m.status_error_mask();
  p.stale_timeout_ms = m.stale_timeout_ms() == 0 ? 100 : m.stale_timeout_ms();
  f.where.check(p.stale_timeout_ms >= 1, "stale_timeout_ms", "must be >= 1 ms");
  try {
    io::validate(l);
  } catch (const std::invalid_argument& e) {
    f.where.fail("max_length_m", e.what());
  }
  return p;
}

EncoderIo::EncoderIo(dds::Node& node, const dds::ServiceContext& ctx, const EncoderIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      driver_(makeEncoderDriver(params.driver, node)),
      out_(node.writer<msg::SensorLengths>(dds::topic::kSensorLengths, dds::qos::kLoop)) {
  spdlog::info(
      "encoder_io: driver {}, range {:.4f}..{:.4f} m, max rate {} m/s, status error mask {:#x}",
      driver_->name(), params_.limits.min_length_m, params_.limits.max_length_m,
      params_.limits.max_rate_m_per_s, params_.limits.status_error_mask);
  health_.set(msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, "waiting for readings");
}

void EncoderIo::stop() {
  stop_.request();
  driver_->interrupt();
}

void EncoderIo::run() {
  io::EncoderInput input(*driver_, params_.limits);
  const auto timeout =
      std::chrono::nanoseconds(static_cast<long long>(params_.stale_timeout_ms * 1e6));
  while (!stop_.requested()) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    const auto r = input.next(timeout);
    if (r == io::EncoderInput::Result::Timeout) {
      if (!stop_.requested())
        health_.set(msg::STATE_STANDBY, msg::REASON_INPUT_MISSING, 1,
                    "no readings from the driver");
      continue;
    }
    const bool is_new = r == io::EncoderInput::Result::New;
    // The sample's time on this computer's clock.
    msg::SensorLengths& out =
        cycle_.onSample(is_new, input.sample(), input.report(), dds::wallNs());
    out_->write(out);
    if (!is_new) continue;
    health_.cycle(!out.all_ok());
    const dds::HealthStatus h = cycle_.health();
    health_.set(h.state, h.reason, h.error_code, h.text);
  }
  spdlog::info("encoder_io: stopping ({} samples with a bad channel)", input.badSamples());
}

}  // namespace hexapod::services
