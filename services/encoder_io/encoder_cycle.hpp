#pragma once
// encoder_io's per-sample logic without DDS: one judged sample (io::EncoderInput) in, the
// SensorLengths message and the Health status out. No allocation per sample (tested in
// tests/unit/services/test_cycle_allocations.cpp): the Health text of a bad channel is rebuilt
// only when the first bad channel or its status changes.
#include "hexapod/dds/health_status.hpp"
#include "hexapod/io/encoder.hpp"

#include <hexapod/idl/SensorLengths.h>

#include <cstdint>

namespace hexapod::services {

class EncoderCycle {
 public:
  /// One result of io::EncoderInput::next other than Timeout, `t_ns` the time here. A new
  /// sample fills the message from `sample` and `report`; a repeat (the lockstep simulator
  /// re-sends a step nobody answered) goes out unchanged but for its time.
  msg::SensorLengths& onSample(bool is_new, const io::EncoderSample& sample,
                               const io::ChannelReport& report, std::uint64_t t_ns);
  /// Health after the last new sample.
  dds::HealthStatus health() const noexcept { return health_; }

 private:
  msg::SensorLengths out_;
  dds::HealthStatus health_{msg::STATE_STANDBY, msg::REASON_WAITING_FOR_INPUT, 0, {}};
  int last_bad_ = -1;
  io::ChannelStatus last_bad_status_{};
  char bad_text_[64] = "";
};

}  // namespace hexapod::services
