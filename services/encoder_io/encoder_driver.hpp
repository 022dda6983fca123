#pragma once
// The encoder driver interface of encoder_io and its simulation implementation.
// A hardware driver (EnDat 2.2 absolute linear encoders, e.g. Heidenhain LC183) implements the
// same interface: read() blocks until the next bus cycle's six positions are latched.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/node.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace hexapod::services {

struct EncoderSample {
  std::uint64_t sequence = 0;           ///< sample counter of the device (simulator step)
  std::array<double, 6> length_m{};     ///< m, joint-to-joint lengths as reported
  std::array<std::uint32_t, 6> status{};  ///< device status word per channel, 0 = ok
};

class EncoderDriver {
 public:
  virtual ~EncoderDriver() = default;
  /// Waits up to `timeout` for the next sample; false on timeout (or interrupt()).
  virtual bool read(EncoderSample& out, std::chrono::milliseconds timeout) = 0;
  virtual void interrupt() = 0;
  virtual std::string name() const = 0;
};

/// Reads the simulator's SimSensorReadings topic (the "field bus" in simulation).
class SimEncoderDriver final : public EncoderDriver {
 public:
  explicit SimEncoderDriver(dds::Node& node);
  bool read(EncoderSample& out, std::chrono::milliseconds timeout) override;
  void interrupt() override { box_.interrupt(); }
  std::string name() const override { return "sim"; }

 private:
  dds::Mailbox<msg::SimSensorReadings> box_;
  std::unique_ptr<dds::Reader<msg::SimSensorReadings>> reader_;
  std::uint64_t seen_ = 0;
  msg::SimSensorReadings last_;
};

std::unique_ptr<EncoderDriver> makeEncoderDriver(const std::string& kind, dds::Node& node);

}  // namespace hexapod::services
