#pragma once
// encoder_io: reads the six linear sensors through an io::EncoderDriver, validates every
// channel (io::EncoderValidator: device status, finite, range, rate of change; common/io) and
// publishes SensorLengths for every sample (the device's rate: 1 kHz).
//   reads:   the driver (simulation: hexapod/sim/SensorReadings)
//   writes:  hexapod/SensorLengths (loop QoS), hexapod/Health
#include "encoder_cycle.hpp"
#include "encoder_driver.hpp"
#include "hexapod/dds/service.hpp"

#include <memory>

namespace hexapod::services {

struct EncoderIoParams {
  std::string driver = "sim";
  io::EncoderLimits limits;       ///< range, rate of change, status mask (common/io)
  double stale_timeout_ms = 100;  ///< ms
};

/// Loads and validates deploy/services/encoder_io.pbtxt (throws ConfigError file:line:field).
EncoderIoParams loadEncoderIoConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

class EncoderIo {
 public:
  EncoderIo(dds::Node& node, const dds::ServiceContext& ctx, const EncoderIoParams& params);
  void run();  ///< until stop()
  void stop();

 private:
  EncoderIoParams params_;
  dds::ServiceHealth health_;
  std::unique_ptr<io::EncoderDriver> driver_;             // input
  std::unique_ptr<dds::Writer<msg::SensorLengths>> out_;  // output
  dds::StopFlag stop_;
  EncoderCycle cycle_;  // the per-sample logic (run() thread)
};

}  // namespace hexapod::services
