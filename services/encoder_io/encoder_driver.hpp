#pragma once
// The simulation implementation of encoder_io's driver interface (hexapod::io::EncoderDriver,
// common/io). A hardware driver (EnDat 2.2 absolute linear encoders, e.g. Heidenhain LC183)
// implements the same interface: read() blocks until the next bus cycle's six positions are
// latched.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/node.hpp"
#include "hexapod/io/encoder.hpp"

#include <memory>
#include <string>

namespace hexapod::services {

/// Reads the simulator's SimSensorReadings topic (the "field bus" in simulation).
class SimEncoderDriver final : public io::EncoderDriver {
 public:
  explicit SimEncoderDriver(dds::Node& node);
  bool read(io::EncoderSample& out, std::chrono::nanoseconds timeout) override;
  void interrupt() override { box_.interrupt(); }
  std::string name() const override { return "sim"; }

 private:
  dds::Mailbox<msg::SimSensorReadings> box_;
  std::unique_ptr<dds::Reader<msg::SimSensorReadings>> reader_;
  std::uint64_t seen_ = 0;
  msg::SimSensorReadings last_;
};

std::unique_ptr<io::EncoderDriver> makeEncoderDriver(const std::string& kind, dds::Node& node);

}  // namespace hexapod::services
