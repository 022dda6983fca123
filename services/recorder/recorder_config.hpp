#pragma once
// The recorder's settings and their loader: RecorderConfig (recorder_config.proto, its common
// block included) + the command line -> RecorderSettings, validated. No DDS here.
#include "hexapod/dds/service.hpp"
#include "hexapod/telemetry/writer.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace hexapod::recorder {

struct RecorderSettings {
  std::string reader_profile = "recorder.reader";
  telemetry::SegmentWriterOptions files;  // directory, prefix, rotation, flush
  double retry_interval_s = 2;
  std::size_t queue_max_samples = 500000;
  int nice = -10;             // every recorder thread (set before the recording participant exists)
  int realtime_priority = 0;  // SCHED_FIFO of the recording participant's threads (0: none)
  double receive_batch_s =
      0.002;  // pause of the receive thread once it has drained its socket (0: none)
  bool gettid_cache = false;
  double max_seconds = 0;  // --seconds: stop after this long (0: until SIGINT/SIGTERM)
  std::vector<std::string> include_topics, exclude_topics;
};

/// The recorder's own command-line options (beside the shared ones).
const std::vector<dds::ServiceOption>& recorderOptions();

/// Loads and checks `args.config_file` (ConfigError naming file:line:col and field) and the
/// recorder's options (UsageError naming the option); fills `ctx` from the common block. The
/// common realtime_priority is taken out of ctx.node into the settings: it is for the
/// recording participant's threads only, not for the service's main thread and Health.
RecorderSettings loadRecorderConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx);

}  // namespace hexapod::recorder
