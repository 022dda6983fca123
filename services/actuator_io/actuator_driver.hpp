#pragma once
// The simulation implementation of actuator_io's driver interface (hexapod::io::ActuatorDriver,
// common/io). A hardware driver (servo amplifiers in current = force mode, brakes) implements
// the same interface.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/node.hpp"
#include "hexapod/io/actuator.hpp"

#include <memory>
#include <string>

namespace hexapod::services {

/// Writes hexapod/sim/ActuatorDrive, reads hexapod/sim/ActuatorStatus.
class SimActuatorDriver final : public io::ActuatorDriver {
 public:
  explicit SimActuatorDriver(dds::Node& node);
  void write(const io::ActuatorDemand& d) override;
  io::ActuatorStatus status() const override;
  std::string name() const override { return "sim"; }

 private:
  std::unique_ptr<dds::Writer<msg::SimActuatorDrive>> drive_;
  dds::Mailbox<msg::SimActuatorStatus> box_;
  std::unique_ptr<dds::Reader<msg::SimActuatorStatus>> status_;
  msg::SimActuatorDrive msg_;
};

std::unique_ptr<io::ActuatorDriver> makeActuatorDriver(const std::string& kind, dds::Node& node);

}  // namespace hexapod::services
