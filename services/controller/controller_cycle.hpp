#pragma once
// The controller's per-wake logic without DDS: each platform state and setpoint in, checked
// (control::StateChecker, control::SetpointChecker: a bad one is refused and counted, never
// applied) and stamped with its arrival on this process's monotonic clock; the input
// supervision on those ages, the enable edge and the law (common/control), the ActuatorCommand
// and the Health status out. No allocation per sample (tests/unit/services/
// test_cycle_allocations.cpp); what is worth a log line comes back as events, logged by the
// service.
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/loop_checks.hpp"
#include "hexapod/control/supervisor.hpp"
#include "hexapod/control/telescope_follower.hpp"
#include "hexapod/dds/health_status.hpp"

#include <hexapod/idl/ActuatorCommand.h>
#include <hexapod/idl/ActuatorFeedback.h>
#include <hexapod/idl/PlatformState.h>
#include <hexapod/idl/Setpoint.h>
#include <hexapod/idl/TelescopeState.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

namespace hexapod::services {

struct ControllerParams {
  control::DecoupledParams law;
  /// Staleness on this process's monotonic clock (ages from arrival): timeouts and when a stale
  /// input latches the fault (common/control).
  control::SupervisorParams supervisor;
  /// What every Setpoint and PlatformState must pass before it is used (common/control).
  control::SetpointLimits setpoint_checks;
  control::StateLimits state_checks;
  double check_period_ms = 0.5;
  double period_s = 1e-3;
  /// Set: the gravity feed-forward follows TelescopeState (law.gravity is its start value);
  /// unset: law.gravity, fixed.
  std::optional<control::TelescopeFollowerParams> telescope;
  double elevation = 1.5707963267948966;  ///< rad, the configured (start-up) elevation
};

/// What one wake did.
struct ControllerStep {
  msg::ActuatorCommand* command = nullptr;  ///< to publish; null: nothing due
  bool edge = false;                        ///< the enable request changed
  control::ControllerState edge_from{}, edge_to{};
  bool faulted = false;  ///< the law entered its fault state in this wake
  /// A refusal worth a log line (at most one a second): the counts and the last one's field.
  const char* refusal_log = nullptr;
};

class ControllerCycle {
 public:
  ControllerCycle(const ControllerParams& params, bool lockstep);  ///< validates (throws)
  /// A platform state arrived at `arrival_ns` (this process's steady clock) from `writer` (an
  /// id of the DDS writer). Apply: run cycle(now, true) next; Resend (the lockstep simulator
  /// re-sent a step): publish lastCommand() again; Refused: counted, not applied.
  control::StateUse onState(const msg::PlatformState& s, std::int64_t arrival_ns,
                            std::uint64_t writer = 0);
  /// A setpoint arrived: kept when it passes the checks (the last good one then ages on),
  /// counted when it does not. True when accepted.
  bool onSetpoint(const msg::Setpoint& s, std::int64_t arrival_ns, std::uint64_t writer = 0);
  /// One wake at `now_ns` (steady clock, the clock of the arrivals): an applied state
  /// (`fresh_state`) or the timer.
  ControllerStep cycle(std::int64_t now_ns, bool fresh_state);
  /// The latest ActuatorFeedback: a latched actuator fault (fault_code != 0) answering a
  /// command sent since the last enable puts the law in its safe state at the next cycle.
  void onFeedback(const msg::ActuatorFeedback& f) noexcept;
  /// A TelescopeState arrived at `arrival_ns` (steady clock): its elevation, stamped with the
  /// arrival, feeds the follower (ignored without ControllerParams::telescope). The follower's
  /// clock: real time, the steady clock; lockstep, the simulated time of the newest applied
  /// platform state (sequence x period), the clock hexapod_sim stamps the same samples on.
  void onTelescope(const msg::TelescopeState& s, std::int64_t arrival_ns) noexcept;
  /// The follower (null: the elevation is fixed by configuration).
  const control::TelescopeFollower* telescope() const noexcept {
    return follower_ ? &*follower_ : nullptr;
  }
  /// How long the timer may sleep before an input can turn stale or a keep-alive is due
  /// (at least `check`; exactly `check` while an input is missing or stale).
  std::chrono::nanoseconds nextCheck(std::chrono::nanoseconds check, std::int64_t now_ns) const;
  /// Leaving: latches the commanded safe state; the last command (brake).
  msg::ActuatorCommand& stopCommand();
  /// Health after the last published command.
  dds::HealthStatus health() const noexcept;
  std::uint64_t states() const noexcept { return states_; }
  /// Lockstep only: the applied state's sample is newer than the accepted setpoint's. The
  /// planner answers the same sensor sample as the estimator but is outside the lockstep loop
  /// (the simulator steps on the controller's answer), so on a busy machine it falls several
  /// samples behind; carried forward by its velocity, a setpoint k samples old is off by
  /// a (k dt)^2 / 2 (0.16 um at 4 samples and 0.02 m/s^2), which the law's derivative term
  /// turns into 400 N force spikes that the sensor cross-check rightly calls a fault. The
  /// service waits for that setpoint (bounded) before it runs the cycle. False when no
  /// setpoint names a sample (none yet, or real time).
  bool setpointBehind() const noexcept {
    return lockstep_ && haveState() && have_setpoint_ && setpoint_.header().source_seq() != 0 &&
           setpoint_.header().source_seq() < state_.header().source_seq();
  }
  /// The last command, to publish again for a re-sent step.
  msg::ActuatorCommand& lastCommand() noexcept { return cmd_; }
  std::uint64_t refusedSetpoints() const noexcept { return setpoint_checker_.refused(); }
  std::uint64_t refusedStates() const noexcept { return state_checker_.refused(); }
  const control::DecoupledController& law() const noexcept { return law_; }

 private:
  bool haveState() const { return states_ > 0; }
  void reportRefusals(std::int64_t now_ns, ControllerStep& step);
  std::string_view refusalText() const noexcept {
    return reported_refusals_ > 0 ? std::string_view(refusal_text_) : std::string_view();
  }

  ControllerParams params_;
  control::DecoupledController law_;
  control::InputSupervisor supervisor_;
  control::SetpointChecker setpoint_checker_;
  control::StateChecker state_checker_;
  bool lockstep_;
  std::uint64_t states_ = 0;  // platform states applied
  msg::PlatformState state_;  // the last applied
  msg::Setpoint setpoint_;    // the last accepted
  std::int64_t state_arrival_ns_ = 0, setpoint_arrival_ns_ = 0;
  bool have_setpoint_ = false, last_enable_ = false;
  // False until the first setpoint: its enable level becomes the "previous" level, so a
  // controller (re)started under a planner that is already enabled stays disabled until the
  // next enable edge (a restart never resumes motion by itself).
  bool enable_level_known_ = false;
  // The actuator fault of the newest feedback, and the sample of the last enable: feedback
  // answering commands from before it (the fault just cleared) does not count.
  std::uint32_t actuator_fault_ = 0;
  std::uint64_t actuator_fault_seq_ = 0, enabled_seq_ = 0;
  msg::ActuatorCommand cmd_;
  std::int64_t last_publish_ns_ = 0;
  // The refusal counts in Health and the log, rewritten at most once a second.
  std::uint64_t reported_refusals_ = 0;
  std::int64_t last_refusal_report_ns_ = 0;
  bool last_refused_setpoint_ = false;  // which checker refused last
  bool refusal_pending_ = false;
  char refusal_text_[160] = {};
  // The live elevation (TelescopeState) and its Health text, rewritten at a change of the
  // stale flag or, while it moves, at most once a second.
  std::optional<control::TelescopeFollower> follower_;
  void reportTelescope(std::int64_t now_ns);
  double telescopeClock(std::int64_t now_ns) const noexcept;  ///< s, the follower's clock
  void rebuildHealthText() noexcept;
  char telescope_text_[80] = {};
  char health_text_[160] = {};  // the refusals (if any), then the elevation
  bool telescope_reported_ = false, telescope_stale_reported_ = false;
  bool telescope_received_reported_ = false;
  double telescope_reported_elevation_ = 0;
  std::int64_t telescope_report_ns_ = 0;
  bool last_cycle_ran_ = false;    // the last wake found every input fresh
  std::int64_t last_wake_ns_ = 0;  // the previous cycle() (real time: the own-stall check)
};

}  // namespace hexapod::services
