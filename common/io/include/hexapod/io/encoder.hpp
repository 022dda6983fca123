#pragma once
// The linear-sensor side of encoder_io, without DDS: the driver interface a sensor bus
// implements (simulation now; EnDat 2.2 absolute encoders such as the Heidenhain LC183
// later), and the per-channel validation of every sample (device status bits, finite, range,
// rate of change, a new sample at all).
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace hexapod::io {

/// One bus cycle: six positions latched together.
struct EncoderSample {
  std::uint64_t sequence = 0;             ///< the device's sample counter
  std::array<double, 6> length_m{};       ///< m, joint-to-joint length as reported
  std::array<std::uint32_t, 6> status{};  ///< device status word per channel, 0 = ok
  /// The temperature probes read with the sample (sensor bars, sensor mounts), K; passed on
  /// unjudged for the estimator's thermal correction. false: no probes on this bus.
  bool temperatures_measured = false;
  std::array<double, 6> bar_temperature_k{};
  double structure_temperature_k = 0;
};

/// What a sensor bus implements. read() blocks until the next cycle's sample is latched.
class EncoderDriver {
 public:
  virtual ~EncoderDriver() = default;
  /// Waits up to `timeout` for the next sample; false on timeout (or after interrupt()).
  virtual bool read(EncoderSample& out, std::chrono::nanoseconds timeout) = 0;
  /// Makes a blocked read() return false (service stop).
  virtual void interrupt() = 0;
  virtual std::string name() const = 0;
};

/// Verdict per channel. Same values and order as msg::ChannelStatus (idl/SensorLengths.idl).
enum class ChannelStatus : std::uint8_t {
  Ok = 0,
  OutOfRange = 1,    ///< outside [min_length_m, max_length_m]
  RateExceeded = 2,  ///< moved faster than max_rate_m_per_s since the channel's last good value
  DeviceError = 3,   ///< a status bit of status_error_mask is set
  Stale = 4,         ///< the sample is not newer than the last one (sequence)
  NotFinite = 5,     ///< NaN or infinite
};
const char* toString(ChannelStatus s) noexcept;

struct EncoderLimits {
  double min_length_m = 0;         ///< m, valid range per channel
  double max_length_m = 0;         ///< m
  double max_rate_m_per_s = 0.05;  ///< m/s
  double period_s = 1e-3;          ///< s, time per sequence step
  /// Status bits that make a channel bad; bits outside the mask are warnings (ignored).
  std::uint32_t status_error_mask = 0xFFFFFFFFu;
};
/// Throws std::invalid_argument naming the field.
void validate(const EncoderLimits& l);

struct ChannelReport {
  std::array<ChannelStatus, 6> status{};
  bool all_ok = false;
  /// Index of the first bad channel, -1 when all are OK.
  int firstBad() const noexcept;
};

/// Judges samples one after the other. The rate check compares each channel with its last
/// GOOD value and the time since then: a reading rejected once (a jump the device did not
/// flag) does not become the reference, so the next sample at the jumped level is rejected
/// too, until the allowed travel max_rate x elapsed time covers the jump. Allocation-free.
class EncoderValidator {
 public:
  explicit EncoderValidator(const EncoderLimits& limits);  ///< validates (throws)
  ChannelReport check(const EncoderSample& s) noexcept;
  /// Forgets the references (the next sample is judged without a rate check).
  void reset() noexcept;
  const EncoderLimits& limits() const noexcept { return limits_; }

 private:
  EncoderLimits limits_;
  bool have_last_ = false;
  std::uint64_t last_sequence_ = 0;
  std::array<bool, 6> have_ref_{};
  std::array<double, 6> ref_length_{};
  std::array<std::uint64_t, 6> ref_sequence_{};
};

/// Driver + validator: what encoder_io's loop calls once per sample.
class EncoderInput {
 public:
  enum class Result {
    Timeout,  ///< no sample within the timeout (or interrupted)
    New,      ///< a new sample, judged: report() is its verdict
    Repeat,   ///< the device sent the last sample again (same sequence and values; the
              ///< lockstep simulator re-sends a step nobody answered): forward it unchanged
  };
  EncoderInput(EncoderDriver& driver, const EncoderLimits& limits);
  Result next(std::chrono::nanoseconds timeout);
  const EncoderSample& sample() const noexcept { return sample_; }
  const ChannelReport& report() const noexcept { return report_; }
  std::uint64_t badSamples() const noexcept { return bad_samples_; }

 private:
  EncoderDriver& driver_;
  EncoderValidator validator_;
  EncoderSample sample_, previous_;
  bool have_previous_ = false;
  ChannelReport report_;
  std::uint64_t bad_samples_ = 0;
};

}  // namespace hexapod::io
