#pragma once
// The actuator driver interface of actuator_io and its simulation implementation. A hardware
// driver (servo amplifiers in current = force mode, brakes) implements the same interface.
#include "hexapod/dds/mailbox.hpp"
#include "hexapod/dds/node.hpp"

#include <array>
#include <memory>
#include <string>

namespace hexapod::services {

struct ActuatorDemand {
  std::uint64_t source_seq = 0, source_time_ns = 0;  ///< the sensor sample it descends from
  bool brake = true;
  std::array<double, 6> force_n{};  ///< N, + pushes the platform away from the base
};

struct ActuatorStatus {
  std::array<double, 6> force_n{};           ///< N, force the drives deliver
  std::array<double, 6> motor_position_m{};  ///< m, at the motor encoders
  std::array<bool, 6> saturated{};
  bool brake_engaged = true;
  bool valid = false;  ///< false: no status from the device yet
};

class ActuatorDriver {
 public:
  virtual ~ActuatorDriver() = default;
  virtual void write(const ActuatorDemand& d) = 0;
  virtual ActuatorStatus status() const = 0;
  virtual std::string name() const = 0;
};

/// Writes hexapod/sim/ActuatorDrive, reads hexapod/sim/ActuatorStatus.
class SimActuatorDriver final : public ActuatorDriver {
 public:
  explicit SimActuatorDriver(dds::Node& node);
  void write(const ActuatorDemand& d) override;
  ActuatorStatus status() const override;
  std::string name() const override { return "sim"; }

 private:
  std::unique_ptr<dds::Writer<msg::SimActuatorDrive>> drive_;
  dds::Mailbox<msg::SimActuatorStatus> box_;
  std::unique_ptr<dds::Reader<msg::SimActuatorStatus>> status_;
  msg::SimActuatorDrive msg_;
};

std::unique_ptr<ActuatorDriver> makeActuatorDriver(const std::string& kind, dds::Node& node);

}  // namespace hexapod::services
