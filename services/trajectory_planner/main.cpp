// trajectory_planner: arguments, config, construct, signals, run, join.
#include "trajectory_planner.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/signals.hpp"

namespace hexapod::services {
namespace {
int run(const dds::ServiceArgs& args) {
  dds::ServiceContext ctx;
  const auto params = loadTrajectoryPlannerConfig(args, ctx);
  dds::setupLogging(ctx.name, ctx.log_dir, ctx.log_level);
  dds::Node node(ctx.node);
  TrajectoryPlanner service(node, ctx, params);
  dds::onStopSignal([&] { service.stop(); });
  service.run();
  return 0;
}
}  // namespace
}  // namespace hexapod::services

int main(int argc, char** argv) {
  return hexapod::dds::serviceMain("trajectory_planner", argc, argv, hexapod::services::run);
}
