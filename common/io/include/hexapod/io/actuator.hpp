#pragma once
// The force-actuator side of actuator_io, without DDS: the driver interface servo amplifiers
// implement (simulation now; amplifiers in current = force mode with brakes later), the checks
// of every command (content, sequence against the hardware cycle, the process's own stall),
// the drives' health (actuator_health.hpp) with its latch, and the amplifier watchdog. The
// rules are written in services/actuator_io/README.md and docs/faults.md.
#include "hexapod/io/actuator_health.hpp"
#include "hexapod/io/actuator_types.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace hexapod::io {

/// ActuatorCommand.mode and .state as they came off the wire (unchecked).
inline constexpr std::uint32_t kModeBrake = 0, kModeForce = 1;
inline constexpr std::uint32_t kControllerEnabled = 1, kControllerStateMax = 2;

/// A controller's command as actuator_io receives it.
struct ActuatorRequest {
  std::uint64_t source_seq = 0, source_time_ns = 0;
  std::uint32_t mode = kModeBrake;     ///< kModeBrake or kModeForce; anything else is refused
  std::uint32_t controller_state = 0;  ///< 0 disabled, 1 enabled, 2 fault
  std::array<double, 6> force_n{};
  std::uint64_t writer = 0;  ///< an id of the DDS writer that sent it (0: unknown, one writer)
};

/// Why a command was refused (not written to the driver).
enum class Refusal : std::uint8_t {
  None = 0,
  BadMode,        ///< mode not BRAKE or FORCE
  BadState,       ///< controller state unknown, or FORCE from a controller not enabled
  NonFinite,      ///< a force is NaN or infinite
  OverLimit,      ///< FORCE with |force| above force_limit_n (refused, not clamped; a
                  ///< BRAKE's holding forces are clamped: the brake is applied)
  OutOfSequence,  ///< older than the last applied command
  Stale,          ///< FORCE answering a sample more than max_cycle_lag hardware cycles old
  Ahead,          ///< answering a sample the hardware has not produced yet
  NoStatus,       ///< FORCE before the drive reported its cycle
  Quarantine,     ///< FORCE within command_timeout after the own stall (queued old commands)
  OtherWriter,    ///< from a second writer while the one last accepted is alive (its newest
                  ///< accepted command younger than command_timeout): one controller drives
  kCount
};
const char* toString(Refusal r) noexcept;

struct ActuatorLimits {
  double force_limit_n = 3e4;        ///< N, |force| per amplifier
  double command_timeout_s = 5e-3;   ///< s, no accepted command for this long -> brakes on
  std::uint64_t max_cycle_lag = 1;   ///< FORCE: hardware cycle - command's sample <= this
  std::uint64_t max_cycle_lead = 1;  ///< command's sample - hardware cycle <= this (DDS race)
  double stall_fault_s = 0.05;       ///< s, own stall longer than this latches (shorter: brake)
  bool lockstep = false;             ///< true: no monotonic ages (the simulator paces the loop)
  ActuatorHealthParams health;
};
/// Throws std::invalid_argument naming the field.
void validate(const ActuatorLimits& l);

/// Request -> demand, unchecked: brake unless force mode, forces as given.
void toDemand(const ActuatorRequest& r, ActuatorDemand& d) noexcept;

/// The driver behind the checks, the health latch and the watchdog. Times in s on the
/// receiver's monotonic clock.
class ActuatorOutput {
 public:
  ActuatorOutput(ActuatorDriver& driver, const ActuatorLimits& limits);  ///< validates (throws)
  /// A command arrived: judge the drive's status, then the command; write it (brake while
  /// latched) or refuse it (nothing written: the last demand stays until the watchdog).
  Refusal command(const ActuatorRequest& r, double now_s);
  /// Called when no command arrived: once the newest accepted command is older than the
  /// timeout (or none ever came) writes a brake demand (keeping the last forces) and returns
  /// true. Call it again while stale to repeat the brake. Detects the own stall too.
  bool watchdog(double now_s);
  /// Brakes now (service stop).
  void brake();
  const ActuatorDemand& demand() const noexcept { return demand_; }
  bool stale() const noexcept { return stale_; }
  /// The latched fault (None: healthy). Released by a controller enable edge on a healthy drive.
  const ActuatorVerdict& fault() const noexcept { return fault_; }
  bool latched() const noexcept { return fault_.code != ActuatorFaultCode::None; }
  /// Changes when the latch is set or released (for a Health text built only then).
  std::uint64_t faultChanges() const noexcept { return fault_changes_; }
  std::uint64_t refused() const noexcept { return refused_total_; }
  std::uint64_t refused(Refusal r) const noexcept { return refused_[static_cast<std::size_t>(r)]; }
  Refusal lastRefusal() const noexcept { return last_refusal_; }
  std::uint64_t stalls() const noexcept { return stalls_; }
  double lastStallS() const noexcept { return last_stall_s_; }  ///< s, the newest stall's length
  double lastCommandS() const noexcept { return last_command_s_; }  ///< the newest accepted
  ActuatorDriver& driver() noexcept { return driver_; }

 private:
  void latch(const ActuatorVerdict& v) noexcept;
  void ran(double now_s) noexcept;  // the own-stall check
  Refusal judge(const ActuatorRequest& r, const ActuatorStatus& s, double now_s) const noexcept;
  void writeBrake() noexcept;
  bool releasable(const ActuatorStatus& s, double now_s) const noexcept;
  bool silent(const ActuatorRequest& r, const ActuatorStatus& s, double now_s) const noexcept;

  ActuatorDriver& driver_;
  ActuatorLimits limits_;
  ActuatorHealth health_;
  ActuatorDemand demand_;  // brake until the first command
  ActuatorVerdict fault_;
  double last_command_s_ = 0, last_run_s_ = 0, quarantine_until_s_ = -1, resume_s_ = -1;
  double last_stall_s_ = 0;
  bool have_command_ = false, have_run_ = false, have_seq_ = false;
  bool stale_ = true;
  std::uint64_t last_seq_ = 0, last_status_cycle_ = 0;
  std::uint64_t writer_ = 0;  // the writer of the last accepted command (0: none or unknown)
  // Controller state of the last accepted command; "enabled" before the first, so that a
  // controller found enabled at start is no enable edge.
  std::uint32_t last_state_ = kControllerEnabled;
  bool have_accepted_ = false, have_status_ = false;
  std::array<std::uint64_t, static_cast<std::size_t>(Refusal::kCount)> refused_{};
  std::uint64_t refused_total_ = 0, fault_changes_ = 0, stalls_ = 0;
  Refusal last_refusal_ = Refusal::None;
};

}  // namespace hexapod::io
