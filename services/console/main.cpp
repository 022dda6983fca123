// hexapod-console: the operator console, the hexapod in a browser (README.md).
//   hexapod-console --config FILE [the shared service options] [--port N] [--bind ADDRESS]
//                   [--www DIR]
// Prints the page's URL (with the session token) and writes it to <log-dir>/console.url.
// Exit codes (dds::ExitCode): 0 ok, 1 run-time error (e.g. the port is taken), 2 usage,
// 3 configuration file, 4 DDS setup.
#include "console.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::console;
  return hexapod::dds::runService<Console>(
      "hexapod-console", argc, argv, loadConsoleConfig, consoleOptions(),
      "The operator console: the hexapod in a browser, commanded through the TCS interface");
}
