#include "hexapod/tcs/planner_cycle.hpp"

#include "hexapod/kinematics/inverse.hpp"

namespace hexapod::tcs {

PlannerCycle::PlannerCycle(const PlannerConfig& config)
    : sensors_(config.geometry.sensors.legs), planner_(config) {}

void PlannerCycle::beforeCommands(const PlannerInputs& in) {
  if (planner_.state() == PlannerState::Disabled) planner_.step(in);
}

const CycleOutput& PlannerCycle::step(const PlannerInputs& in) {
  out_.setpoint = planner_.step(in);
  const Pose& pose = out_.setpoint.sample.pose;
  out_.sensor_lengths = legLengths(sensors_, pose);
  out_.sensor_velocity = lengthJacobian(sensors_, pose) * out_.setpoint.sample.velocity;
  return out_;
}

}  // namespace hexapod::tcs
