// trajectory_planner: the config is loaded and validated before anything starts (dds::runService).
#include "trajectory_planner.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::TrajectoryPlanner>(
      "trajectory_planner", argc, argv, hexapod::services::loadTrajectoryPlannerConfig, {},
      "The TCS interface: commands, moves and tracking; publishes the Setpoint and HexapodStatus");
}
