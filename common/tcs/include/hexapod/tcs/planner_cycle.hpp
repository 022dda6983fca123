#pragma once
// trajectory_planner's control period without DDS: the planner's step, then what the Setpoint
// message carries besides the pose: the sensor lengths the pose implies (inverse kinematics)
// and their rates along the path (length Jacobian x pose velocity). The service converts
// messages and publishes; this is the per-period work, allocation-free once warm (checked in
// tests/unit/tcs/test_planner_cycle.cpp with the allocation counter of tests/unit/support).
#include "hexapod/tcs/planner.hpp"

namespace hexapod::tcs {

struct CycleOutput {
  SetpointOut setpoint;
  Vector6d sensor_lengths = Vector6d::Zero();   ///< m
  Vector6d sensor_velocity = Vector6d::Zero();  ///< m/s
};

class PlannerCycle {
 public:
  /// Throws std::invalid_argument as Planner does.
  explicit PlannerCycle(const PlannerConfig& config);

  /// Commands and track samples go to the planner directly (they arrive between periods;
  /// acks and events are taken from it after step()).
  Planner& planner() { return planner_; }
  const Planner& planner() const { return planner_; }

  /// Commands received this period are handled after this and before step(): a disabled
  /// planner takes this period's estimate first, so an ENABLE in the same period has it.
  void beforeCommands(const PlannerInputs& in);
  /// One control period.
  const CycleOutput& step(const PlannerInputs& in);

 private:
  LegSet sensors_;
  Planner planner_;
  CycleOutput out_;
};

}  // namespace hexapod::tcs
