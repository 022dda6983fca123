#include "actuator_cycle.hpp"

namespace hexapod::services {

ActuatorCycle::ActuatorCycle(io::ActuatorDriver& driver, const io::ActuatorLimits& limits)
    : output_(driver, limits) {}

bool ActuatorCycle::apply(const msg::ActuatorCommand& c, double now_s) {
  io::ActuatorRequest req;
  req.source_seq = c.header().source_seq();
  req.source_time_ns = c.header().source_time_ns();
  req.force_mode = c.mode() == msg::ACTUATOR_FORCE;
  req.force_n = c.force_n();
  const bool ok = output_.command(req, now_s);
  const bool brake = output_.demand().brake;
  health_ = {brake ? msg::STATE_DISABLED : msg::STATE_ENABLED,
             brake ? msg::REASON_BRAKED : msg::REASON_NONE,
             0,
             {}};
  return ok;
}

bool ActuatorCycle::watchdog(double now_s) {
  if (!output_.watchdog(now_s)) return false;
  health_ = {msg::STATE_STANDBY, msg::REASON_INPUT_MISSING, 1, "no actuator command: brakes on"};
  return true;
}

msg::ActuatorFeedback& ActuatorCycle::feedback() {
  const io::ActuatorDemand& demand = output_.demand();
  const io::ActuatorStatus st = output_.driver().status();
  fb_.header().source_seq(demand.source_seq);
  fb_.header().source_time_ns(demand.source_time_ns);
  fb_.mode(demand.brake ? msg::ACTUATOR_BRAKE : msg::ACTUATOR_FORCE);
  fb_.force_n(st.valid ? st.force_n : demand.force_n);
  fb_.motor_position_m(st.motor_position_m);
  fb_.saturated(st.saturated);
  fb_.brake_engaged(st.valid ? st.brake_engaged : demand.brake);
  fb_.motor_seq(st.valid ? st.sequence : 0);
  return fb_;
}

}  // namespace hexapod::services
