#pragma once
// What both control laws share around their update(): the lifecycle (enable, disable, the
// safe state, clearing a fault), the PID, the command and the hold forces it falls back to.
// One implementation; DecoupledController and ConventionalController derive from it (CRTP: a
// law may add `void onSafeState() noexcept` to clear its own outputs in the safe state).
#include "hexapod/control/pid.hpp"
#include "hexapod/control/safety.hpp"

namespace hexapod::control {

template <class Law>
class LawLifecycle {
 public:
  /// Disabled -> Enabled, resets the PID (the next sample re-seeds it). False (rejected) in
  /// Fault: clearFault() first. True without effect when already Enabled.
  bool enable() noexcept {
    if (life_.state() == ControllerState::Enabled) return true;
    if (!life_.enable()) return false;
    pid_.reset();
    have_sample_ = false;
    freeze_integrator_ = false;
    return true;
  }
  /// -> Disabled (brakes, hold forces), from Enabled. No effect on the state in Fault.
  void disable() noexcept {
    life_.disable();
    pid_.reset();
    holdCommand();
  }
  /// The safe state: brakes on (mode Brake, force = the hold forces of the last valid pose),
  /// integrators reset. Idempotent: a second call keeps the first reason.
  void enterSafeState(FaultCode reason) noexcept {
    life_.enterFault(reason);
    pid_.reset();
    static_cast<Law*>(this)->onSafeState();
    holdCommand();
  }
  /// Fault -> Disabled. False when not in Fault.
  bool clearFault() noexcept { return life_.clearFault(); }

  ControllerState state() const noexcept { return life_.state(); }
  FaultCode fault() const noexcept { return life_.fault(); }
  const ActuatorCommand& command() const noexcept { return command_; }
  const Pid6& pid() const noexcept { return pid_; }

 protected:
  explicit LawLifecycle(const Pid6Params& pid) : pid_(pid) {}
  /// Default hook: nothing of the law's own to clear.
  void onSafeState() noexcept {}
  void holdCommand() noexcept {
    command_.mode = ActuatorMode::Brake;
    command_.force = hold_;
  }

  Lifecycle life_;
  Pid6 pid_;
  ActuatorCommand command_;
  Vector6d hold_ = Vector6d::Zero();  ///< N, gravity hold of the last valid pose (Brake forces)
  bool have_sample_ = false;          ///< false: the next sample is the first after enable
  bool freeze_integrator_ = false;    ///< a force limit clamped last cycle
};

}  // namespace hexapod::control
