#pragma once
// The force-actuator side of actuator_io, without DDS: the driver interface servo amplifiers
// implement (simulation now; amplifiers in current = force mode with brakes later), the
// command limiting (force limits, mode) and the amplifier watchdog.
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
  bool valid = false;  ///< false: no status from the device yet
  /// The sensor sample (simulator step) the positions and forces were read at (0: unknown).
  std::uint64_t sequence = 0;
};

class ActuatorDriver {
 public:
  virtual ~ActuatorDriver() = default;
  virtual void write(const ActuatorDemand& d) = 0;
  virtual ActuatorStatus status() const = 0;
  virtual std::string name() const = 0;
};

/// A controller's command as actuator_io receives it.
struct ActuatorRequest {
  std::uint64_t source_seq = 0, source_time_ns = 0;
  bool force_mode = false;  ///< false: brake
  std::array<double, 6> force_n{};
};

struct ActuatorLimits {
  double force_limit_n = 3e4;       ///< N, |force| per amplifier
  double command_timeout_s = 0.02;  ///< s, no command for this long -> brakes on
};
/// Throws std::invalid_argument naming the field.
void validate(const ActuatorLimits& l);

/// Request -> demand: forces clamped to +-force_limit_n, brake unless force mode. A
/// non-finite force brakes (that channel's force 0). Returns false when it had to brake
/// because of a non-finite force.
bool toDemand(const ActuatorLimits& l, const ActuatorRequest& r, ActuatorDemand& d) noexcept;

/// The driver with the limits and the watchdog in front of it. Times in s on one clock.
class ActuatorOutput {
 public:
  ActuatorOutput(ActuatorDriver& driver, const ActuatorLimits& limits);  ///< validates (throws)
  /// A command arrived: limit it and write it. False when a non-finite force made it brake.
  bool command(const ActuatorRequest& r, double now_s);
  /// Called when no command arrived: once the newest command is older than the timeout (or
  /// none ever came) writes a brake demand (keeping the last forces) and returns true. Call
  /// it again while stale to repeat the brake.
  bool watchdog(double now_s);
  /// Brakes now (service stop).
  void brake();
  const ActuatorDemand& demand() const noexcept { return demand_; }
  bool stale() const noexcept { return stale_; }
  ActuatorDriver& driver() noexcept { return driver_; }

 private:
  ActuatorDriver& driver_;
  ActuatorLimits limits_;
  ActuatorDemand demand_;  // brake until the first command
  double last_command_s_ = 0;
  bool have_command_ = false;
  bool stale_ = true;
};

}  // namespace hexapod::io
