#include "encoder_cycle.hpp"

#include <fmt/format.h>

namespace hexapod::services {

msg::SensorLengths& EncoderCycle::onSample(bool is_new, const io::EncoderSample& s,
                                           const io::ChannelReport& rep, std::uint64_t t_ns) {
  out_.header().source_time_ns(t_ns);
  if (!is_new) return out_;
  out_.header().source_seq(s.sequence);
  out_.length_m(s.length_m);
  for (int n = 0; n < 6; ++n) out_.status()[n] = static_cast<msg::ChannelStatus>(rep.status[n]);
  out_.all_ok(rep.all_ok);
  out_.temperatures_measured(s.temperatures_measured);
  out_.bar_temperature_k(s.bar_temperature_k);
  out_.structure_temperature_k(s.structure_temperature_k);
  if (rep.all_ok) {
    health_ = {msg::STATE_ENABLED, msg::REASON_NONE, 0, {}};
    return out_;
  }
  const int bad = rep.firstBad();
  const auto status = rep.status[bad];
  if (bad != last_bad_ || status != last_bad_status_) {
    const auto r = fmt::format_to_n(bad_text_, sizeof bad_text_ - 1, "channel {} {}", bad + 1,
                                    io::toString(status));
    *r.out = '\0';
    last_bad_ = bad;
    last_bad_status_ = status;
  }
  health_ = {msg::STATE_ENABLED, msg::REASON_SENSOR_CHANNEL, 2, bad_text_};
  return out_;
}

}  // namespace hexapod::services
