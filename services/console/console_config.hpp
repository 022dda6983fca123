#pragma once
// hexapod-console's configuration (console.proto, deploy/services/console.pbtxt), validated at
// start-up: every error names file, line and field. No DDS participant: unit-tested.
#include "hexapod/dds/service.hpp"
#include "hexapod/kinematics/hexapod_geometry.hpp"

#include <string>
#include <vector>

namespace hexapod::console {

struct ConsoleSettings {
  HexapodGeometry geometry;
  std::string bind_address = "127.0.0.1";
  int port = 8080;  ///< 0: any free port (the URL names the one taken)
  double stream_rate_hz = 30;
  unsigned max_clients = 16;
  double health_stale_s = 1.0;
  double command_valid_for_s = 5.0;
  std::string www_dir;  ///< resolved: an existing directory with index.html
  std::string javascript_dir = "/usr/share/javascript";
  bool remote_view = false;
  std::string recordings_dir;  ///< empty: no recording browser
};

/// The console's own options: --port N, --bind ADDRESS, --www DIR.
const std::vector<dds::ServiceOption>& consoleOptions();

/// Loads and validates the config named by `args` (with its --port / --bind / --www
/// overrides) and fills `ctx`. Throws ConfigError (file:line: field: what) or UsageError.
ConsoleSettings loadConsoleConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

/// Where the page is when the config does not say: the package's share directory next to the
/// executable (<exe>/../../share/hexapod/console/www), else the source tree's.
std::string defaultWwwDir();

}  // namespace hexapod::console
