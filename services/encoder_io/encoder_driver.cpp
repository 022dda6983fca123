#include "encoder_driver.hpp"

#include <stdexcept>

namespace hexapod::services {

SimEncoderDriver::SimEncoderDriver(dds::Node& node)
    : reader_(node.reader<msg::SimSensorReadings>(
          dds::topic::kSimSensorReadings, dds::qos::kLoop,
          [this](const msg::SimSensorReadings& s, const dds::fdds::SampleInfo&) { box_.put(s); })) {
}

bool SimEncoderDriver::read(io::EncoderSample& out, std::chrono::nanoseconds timeout) {
  if (!box_.waitNewer(seen_, last_, std::chrono::steady_clock::now() + timeout)) return false;
  out.sequence = last_.header().source_seq();
  out.length_m = last_.length_m();
  out.status = last_.status_bits();
  out.temperatures_measured = last_.temperatures_measured();
  out.bar_temperature_k = last_.bar_temperature_k();
  out.structure_temperature_k = last_.structure_temperature_k();
  return true;
}

std::unique_ptr<io::EncoderDriver> makeEncoderDriver(const std::string& kind, dds::Node& node) {
  if (kind == "sim") return std::make_unique<SimEncoderDriver>(node);
  throw std::invalid_argument("unknown encoder driver \"" + kind + "\" (available: sim)");
}

}  // namespace hexapod::services
