#include "actuator_driver.hpp"

#include <stdexcept>

namespace hexapod::services {

SimActuatorDriver::SimActuatorDriver(dds::Node& node)
    : drive_(node.writer<msg::SimActuatorDrive>(dds::topic::kSimActuatorDrive, dds::qos::kLoop)),
      status_(node.reader<msg::SimActuatorStatus>(
          dds::topic::kSimActuatorStatus, dds::qos::kLoop,
          [this](const msg::SimActuatorStatus& s, const dds::fdds::SampleInfo&) { box_.put(s); })) {
}

void SimActuatorDriver::write(const io::ActuatorDemand& d) {
  msg_.header().source_seq(d.source_seq);
  msg_.header().source_time_ns(d.source_time_ns);
  msg_.brake(d.brake);
  msg_.force_n(d.force_n);
  drive_->write(msg_);
}

io::ActuatorStatus SimActuatorDriver::status() const {
  io::ActuatorStatus s;
  msg::SimActuatorStatus m;
  if (!box_.latest(m)) return s;
  s.force_n = m.force_n();
  s.motor_position_m = m.motor_position_m();
  s.saturated = m.saturated();
  s.brake_engaged = m.brake_engaged();
  s.sequence = m.header().source_seq();
  s.valid = true;
  return s;
}

std::unique_ptr<io::ActuatorDriver> makeActuatorDriver(const std::string& kind, dds::Node& node) {
  if (kind == "sim") return std::make_unique<SimActuatorDriver>(node);
  throw std::invalid_argument("unknown actuator driver \"" + kind + "\" (available: sim)");
}

}  // namespace hexapod::services
