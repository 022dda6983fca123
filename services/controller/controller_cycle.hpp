#pragma once
// The controller's per-wake logic without DDS: the latest platform state and setpoint in,
// the input supervision, the enable edge and the law (common/control), the ActuatorCommand
// and the Health status out. No allocation per sample (tests/unit/services/
// test_cycle_allocations.cpp); what is worth a log line comes back as events, logged by the
// service.
#include "hexapod/control/decoupled.hpp"
#include "hexapod/control/supervisor.hpp"
#include "hexapod/dds/health_status.hpp"

#include <hexapod/idl/ActuatorCommand.h>
#include <hexapod/idl/ActuatorFeedback.h>
#include <hexapod/idl/PlatformState.h>
#include <hexapod/idl/Setpoint.h>

#include <chrono>
#include <cstdint>

namespace hexapod::services {

struct ControllerParams {
  control::DecoupledParams law;
  /// Wall-clock staleness: timeouts and when a stale input latches the fault (common/control).
  control::SupervisorParams supervisor;
  double check_period_ms = 0.5;
  double period_s = 1e-3;
};

/// What one wake did.
struct ControllerStep {
  msg::ActuatorCommand* command = nullptr;  ///< to publish; null: nothing due
  bool edge = false;                        ///< the enable request changed
  control::ControllerState edge_from{}, edge_to{};
  bool faulted = false;  ///< the law entered its fault state in this wake
};

class ControllerCycle {
 public:
  ControllerCycle(const ControllerParams& params, bool lockstep);  ///< validates (throws)
  /// A platform state arrived; run cycle(now, true, ...) next.
  void onState(const msg::PlatformState& s);
  /// The latest ActuatorFeedback: a latched actuator fault (fault_code != 0) answering a
  /// command sent since the last enable puts the law in its safe state at the next cycle.
  void onFeedback(const msg::ActuatorFeedback& f) noexcept;
  /// One wake at `now_ns` (wall clock): an arrival (`fresh_state`) or the timer. `setpoint`:
  /// the latest setpoint when one is known (null: none arrived yet).
  ControllerStep cycle(std::uint64_t now_ns, bool fresh_state, const msg::Setpoint* setpoint);
  /// How long the timer may sleep before an input can turn stale or a keep-alive is due
  /// (at least `check`; exactly `check` while an input is missing or stale).
  std::chrono::nanoseconds nextCheck(std::chrono::nanoseconds check, std::uint64_t now_ns) const;
  /// Leaving: latches the commanded safe state; the last command (brake).
  msg::ActuatorCommand& stopCommand();
  /// Health after the last published command.
  dds::HealthStatus health() const noexcept;
  std::uint64_t states() const noexcept { return states_; }
  const control::DecoupledController& law() const noexcept { return law_; }

 private:
  bool haveState() const { return states_ > 0; }

  ControllerParams params_;
  control::DecoupledController law_;
  control::InputSupervisor supervisor_;
  bool lockstep_;
  std::uint64_t states_ = 0;  // platform states received
  msg::PlatformState state_;
  msg::Setpoint setpoint_;
  bool have_setpoint_ = false, last_enable_ = false;
  // The actuator fault of the newest feedback, and the sample of the last enable: feedback
  // answering commands from before it (the fault just cleared) does not count.
  std::uint32_t actuator_fault_ = 0;
  std::uint64_t actuator_fault_seq_ = 0, enabled_seq_ = 0;
  msg::ActuatorCommand cmd_;
  std::uint64_t last_publish_ns_ = 0;
  bool last_cycle_ran_ = false;  // the last wake found every input fresh
};

}  // namespace hexapod::services
