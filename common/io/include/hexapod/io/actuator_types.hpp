#pragma once
// The actuator driver interface (servo amplifiers in current = force mode with brakes; the
// simulation now) and what goes through it: demands out, status back.
#include <array>
#include <cstdint>
#include <string>

namespace hexapod::io {

/// What a driver is told to do.
struct ActuatorDemand {
  std::uint64_t source_seq = 0, source_time_ns = 0;  ///< the sensor sample it descends from
  bool brake = true;                                 ///< true: brakes on, nothing moves
  std::array<double, 6> force_n{};  ///< N, + pushes the platform away from the base
};

/// What a driver reports back.
struct ActuatorStatus {
  std::array<double, 6> force_n{};           ///< N, force the drives deliver
  std::array<double, 6> motor_position_m{};  ///< m, at the motor encoders
  std::array<bool, 6> saturated{};
  bool brake_engaged = true;
  bool valid = false;       ///< false: no status from the device yet
  std::uint64_t cycle = 0;  ///< the hardware (field bus) cycle of this status
  double age_s = 0;         ///< s, since it arrived, on the receiver's monotonic clock
};

class ActuatorDriver {
 public:
  virtual ~ActuatorDriver() = default;
  virtual void write(const ActuatorDemand& d) = 0;
  virtual ActuatorStatus status() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace hexapod::io
