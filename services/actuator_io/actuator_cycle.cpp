#include "actuator_cycle.hpp"

#include <cstdio>

namespace hexapod::services {

ActuatorCycle::ActuatorCycle(io::ActuatorDriver& driver, const io::ActuatorLimits& limits)
    : output_(driver, limits) {}

io::Refusal ActuatorCycle::apply(const msg::ActuatorCommand& c, double now_s,
                                 std::uint64_t writer) {
  io::ActuatorRequest req;
  req.writer = writer;
  req.source_seq = c.header().source_seq();
  req.source_time_ns = c.header().source_time_ns();
  // The enum as it came off the wire: a garbage value must be refused, not mapped.
  req.mode = static_cast<std::uint32_t>(c.mode());
  req.controller_state = c.state();
  req.force_n = c.force_n();
  const io::Refusal why = output_.command(req, now_s);
  updateHealth(false);
  return why;
}

bool ActuatorCycle::watchdog(double now_s) {
  const bool braked = output_.watchdog(now_s);
  updateHealth(braked);
  return braked || fault_changed_;
}

void ActuatorCycle::updateHealth(bool watchdog_braked) {
  fault_changed_ = output_.faultChanges() != seen_changes_;
  seen_changes_ = output_.faultChanges();
  if (output_.latched()) {
    const io::ActuatorVerdict& f = output_.fault();
    if (fault_changed_) {
      // Built only when the latch changes: no formatting per sample.
      if (f.channel < io::kAllActuators)
        std::snprintf(text_.data(), text_.size(), "actuator %u %s: %.0f N, expected %.0f N",
                      f.channel + 1, io::toString(f.code), f.applied_n, f.expected_n);
      else if (f.code == io::ActuatorFaultCode::Stalled)
        std::snprintf(text_.data(), text_.size(), "%s for %.0f ms: brakes on", io::toString(f.code),
                      1e3 * output_.lastStallS());
      else
        std::snprintf(text_.data(), text_.size(), "%s: brakes on", io::toString(f.code));
    }
    health_ = {msg::STATE_FAULT, msg::REASON_ACTUATOR_FAULT, static_cast<std::uint32_t>(f.code),
               text_.data()};
    return;
  }
  if (watchdog_braked) {
    health_ = {msg::STATE_STANDBY, msg::REASON_INPUT_MISSING, 1, "no actuator command: brakes on"};
    return;
  }
  const bool brake = output_.demand().brake;
  health_ = {brake ? msg::STATE_DISABLED : msg::STATE_ENABLED,
             brake ? msg::REASON_BRAKED : msg::REASON_NONE,
             0,
             {}};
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
  const io::ActuatorVerdict& f = output_.fault();
  fb_.fault_code(static_cast<std::uint32_t>(f.code));
  fb_.fault_channel(f.channel);
  fb_.refused(output_.refused());
  fb_.motor_seq(st.valid ? st.cycle : 0);
  return fb_;
}

}  // namespace hexapod::services
