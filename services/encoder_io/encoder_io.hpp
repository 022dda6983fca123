#pragma once
// encoder_io: reads the six linear sensors through an EncoderDriver, validates every channel
// (finite, device status, range, rate of change) and publishes SensorLengths for every
// sample (the device's rate: 1 kHz).
//   reads:   the driver (simulation: hexapod/sim/SensorReadings)
//   writes:  hexapod/SensorLengths (loop QoS), hexapod/Health
#include "encoder_driver.hpp"
#include "hexapod/dds/service.hpp"

#include <memory>

namespace hexapod::services {

struct EncoderIoParams {
  std::string driver = "sim";
  double min_length_m = 0, max_length_m = 0;  ///< m, valid range
  double max_rate_m_per_s = 0.05;             ///< m/s
  double period_s = 1e-3;                     ///< s
  double stale_timeout_ms = 100;              ///< ms
};

/// Loads and validates deploy/services/encoder_io.pbtxt (throws ConfigError file:line:field).
EncoderIoParams loadEncoderIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

/// The channel checks (pure function; unit-testable without DDS).
void validateChannels(const EncoderIoParams& p, const EncoderSample& s, const EncoderSample* previous,
                      msg::SensorLengths& out);

class EncoderIo {
 public:
  EncoderIo(dds::Node& node, const dds::ServiceContext& ctx, const EncoderIoParams& params);
  void run();   ///< until stop()
  void stop();

 private:
  EncoderIoParams params_;
  dds::ServiceHealth health_;
  std::unique_ptr<EncoderDriver> driver_;                   // input
  std::unique_ptr<dds::Writer<msg::SensorLengths>> out_;    // output
  dds::StopFlag stop_;
};

}  // namespace hexapod::services
