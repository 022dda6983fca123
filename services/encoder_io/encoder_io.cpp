#include "encoder_io.hpp"

#include "encoder_io.pb.h"
#include "hexapod/config/geometry_config.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace hexapod::services {

EncoderIoParams loadEncoderIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::EncoderIoConfig>(args.config_file);
  const auto& m = f.message;
  ctx = dds::resolveContext("encoder_io", args, m.common(), f.where);
  EncoderIoParams p;
  p.driver = m.driver().empty() ? "sim" : m.driver();
  f.where.check(p.driver == "sim", "driver", "unknown driver \"" + p.driver + "\" (available: sim)");
  p.min_length_m = m.min_length_m();
  p.max_length_m = m.max_length_m();
  if (p.min_length_m == 0 && p.max_length_m == 0) {
    f.where.check(!m.geometry_file().empty(), "geometry_file", "missing (needed for the sensor range)");
    const auto g = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
    p.min_length_m = g.limits.sensors.min_length;
    p.max_length_m = g.limits.sensors.max_length;
  }
  f.where.check(p.min_length_m > 0 && p.max_length_m > p.min_length_m, "max_length_m",
                "need 0 < min_length_m < max_length_m");
  p.max_rate_m_per_s = m.max_rate_m_per_s();
  f.where.check(p.max_rate_m_per_s > 0 && std::isfinite(p.max_rate_m_per_s), "max_rate_m_per_s", "must be > 0");
  p.period_s = m.period_s() == 0 ? 1e-3 : m.period_s();
  f.where.check(p.period_s >= 1e-5 && p.period_s <= 0.1, "period_s", "must be within 1e-5..0.1 s");
  p.stale_timeout_ms = m.stale_timeout_ms() == 0 ? 100 : m.stale_timeout_ms();
  f.where.check(p.stale_timeout_ms >= 1, "stale_timeout_ms", "must be >= 1 ms");
  return p;
}

void validateChannels(const EncoderIoParams& p, const EncoderSample& s, const EncoderSample* prev,
                      msg::SensorLengths& out) {
  bool all_ok = true;
  for (int n = 0; n < 6; ++n) {
    const double L = s.length_m[n];
    msg::ChannelStatus st = msg::CHANNEL_OK;
    if (s.status[n] != 0) {
      st = msg::CHANNEL_DEVICE_ERROR;
    } else if (!std::isfinite(L)) {
      st = msg::CHANNEL_NOT_FINITE;
    } else if (L < p.min_length_m || L > p.max_length_m) {
      st = msg::CHANNEL_OUT_OF_RANGE;
    } else if (prev && prev->status[n] == 0 && std::isfinite(prev->length_m[n]) && s.sequence > prev->sequence) {
      const double dt = static_cast<double>(s.sequence - prev->sequence) * p.period_s;
      if (std::abs(L - prev->length_m[n]) > p.max_rate_m_per_s * dt) st = msg::CHANNEL_RATE_EXCEEDED;
    } else if (prev && s.sequence == prev->sequence) {
      st = msg::CHANNEL_STALE;
    }
    out.length_m()[n] = L;
    out.status()[n] = st;
    all_ok = all_ok && st == msg::CHANNEL_OK;
  }
  out.all_ok(all_ok);
}

EncoderIo::EncoderIo(dds::Node& node, const dds::ServiceContext& ctx, const EncoderIoParams& params)
    : params_(params),
      health_(node, ctx.name, ctx.heartbeat_hz),
      driver_(makeEncoderDriver(params.driver, node)),
      out_(node.writer<msg::SensorLengths>(dds::topic::kSensorLengths, dds::qos::kLoop)) {
  spdlog::info("encoder_io: driver {}, range {:.4f}..{:.4f} m, max rate {} m/s", driver_->name(),
               params_.min_length_m, params_.max_length_m, params_.max_rate_m_per_s);
  health_.set(msg::STATE_STANDBY, 0, "waiting for readings");
}

void EncoderIo::stop() {
  stop_.request();
  driver_->interrupt();
}

void EncoderIo::run() {
  EncoderSample sample, previous;
  bool have_previous = false;
  msg::SensorLengths out;
  std::uint64_t bad_samples = 0;
  const auto timeout = std::chrono::milliseconds(static_cast<long>(params_.stale_timeout_ms));
  while (!stop_.requested()) {
    if (!driver_->read(sample, timeout)) {
      if (!stop_.requested()) health_.set(msg::STATE_STANDBY, 1, "no readings from the driver");
      continue;
    }
    const std::uint64_t t = dds::wallNs();  // the sample's time on this computer's clock
    if (have_previous && sample.sequence == previous.sequence && sample.length_m == previous.length_m) {
      // The device sent the same sample again (the lockstep simulator re-sends a step nobody
      // answered): forward it unchanged, do not judge it against itself.
      out.header().source_time_ns(t);
      out_->write(out);
      continue;
    }
    validateChannels(params_, sample, have_previous ? &previous : nullptr, out);
    out.header().source_time_ns(t);
    out.header().source_seq(sample.sequence);
    out_->write(out);
    health_.cycle(!out.all_ok());
    if (out.all_ok()) {
      health_.set(msg::STATE_ENABLED, 0, "");
    } else {
      ++bad_samples;
      int bad = 0;
      while (bad < 5 && out.status()[bad] == msg::CHANNEL_OK) ++bad;
      health_.set(msg::STATE_ENABLED, 2, "channel " + std::to_string(bad + 1) + " status " +
                                             std::to_string(static_cast<int>(out.status()[bad])));
    }
    previous = sample;
    have_previous = true;
  }
  spdlog::info("encoder_io: stopping ({} samples with a bad channel)", bad_samples);
}

}  // namespace hexapod::services
