// recorder: records every topic of a DDS domain to disk. See README.md.
//   recorder --config FILE [the shared service options] [--output DIR] [--seconds S]
// Exit codes (dds::ExitCode): 0 ok, 1 the recording could not (fully) be written or another
// run-time error, 2 usage, 3 configuration file, 4 DDS setup.
#include "recorder.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::recorder;
  return hexapod::dds::runService<Recorder>("recorder", argc, argv, loadRecorderConfig,
                                            recorderOptions(),
                                            "Records every topic of a DDS domain to disk");
}
