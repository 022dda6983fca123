#pragma once
// controller: the decoupled law (hexapod::control::DecoupledController) on every platform
// state; safe on its own.
//   reads:   hexapod/PlatformState (trigger, loop QoS; the law runs on the DDS listener thread,
//            a hand-over to another thread costs a wake per sample), hexapod/Setpoint (the
//            last accepted); each sample is checked and stamped with its arrival on this
//            process's steady clock on the listener thread (ControllerCycle), a bad one refused
//            and counted (Health text, a log line a second); hexapod/ActuatorFeedback
//            (latest: the latched actuator fault); hexapod/TelescopeState (the elevation for
//            the gravity feed-forward, control::TelescopeFollower: ramped, held and reported in
//            Health when the stream stops)
//   writes:  hexapod/ActuatorCommand (one per platform state, plus on its own timer when the
//            inputs go stale), hexapod/Health
// Safe state (mode BRAKE): no accepted platform state for state_timeout_ms or setpoint for
// setpoint_timeout_ms (checked when they can turn stale, then every check_period_ms) brake at once
// and latch after stale_fault_after_ms (control::InputSupervisor); invalid pose, following error,
// bad conditioning latch at once (the law); an actuator fault latched by actuator_io
// (ActuatorFeedback.fault_code) latches FaultCode::ActuatorFault. A rising edge of Setpoint.enable
// clears the fault and enables again (control::followEnable). The decisions live in common/control.
#include "controller_cycle.hpp"
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/dds/service.hpp"

#include <memory>

namespace hexapod::services {

ControllerParams loadControllerConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

class Controller {
 public:
  Controller(dds::Node& node, const dds::ServiceContext& ctx, const ControllerParams& params);
  ~Controller();
  void run();  ///< the staleness timer, until stop()
  void stop();

 private:
  void onState(const msg::PlatformState& s, std::uint64_t writer);  ///< DDS listener thread
  void cycle(bool fresh_state);                                     ///< inside gate_
  void logRefusal(const ControllerStep& step);

  ControllerParams params_;
  ControllerCycle core_;  // the per-wake logic (inside gate_)
  dds::ServiceHealth health_;
  dds::ListenerGate gate_;  // onState and the timer, between construction and stop()
  std::unique_ptr<dds::Reader<msg::PlatformState>> state_in_;        // input (trigger)
  std::unique_ptr<dds::Reader<msg::Setpoint>> setpoint_in_;          // input (latest)
  std::unique_ptr<dds::Reader<msg::ActuatorFeedback>> feedback_in_;  // input (latest)
  std::unique_ptr<dds::Reader<msg::TelescopeState>> telescope_in_;   // input (elevation)
  std::unique_ptr<dds::Writer<msg::ActuatorCommand>> out_;           // output
  dds::StopFlag stop_;
  // Lockstep: an applied state waiting for the setpoint of its sample (ControllerCycle::
  // setpointBehind), since this steady-clock time; run by that setpoint or, at the latest,
  // kLockstepSetpointWait later by the timer (a planner that is gone or refused).
  bool pending_ = false;
  std::int64_t pending_since_ns_ = 0;
};

}  // namespace hexapod::services
