// hexapod_sim: arguments, config, construct, signals, run, join.
#include "hexapod_sim.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/signals.hpp"

namespace hexapod::services {
namespace {
int run(const dds::ServiceArgs& args) {
  dds::ServiceContext ctx;
  const auto params = loadHexapodSimConfig(args, ctx);
  dds::setupLogging(ctx.name, ctx.log_dir, ctx.log_level);
  dds::Node node(ctx.node);
  HexapodSim service(node, ctx, params);
  dds::onStopSignal([&] { service.stop(); });
  service.run();
  return 0;
}
}  // namespace
}  // namespace hexapod::services

int main(int argc, char** argv) {
  return hexapod::dds::serviceMain("hexapod_sim", argc, argv, hexapod::services::run);
}
