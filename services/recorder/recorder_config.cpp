#include "recorder_config.hpp"

#include "hexapod/config/text_proto.hpp"
#include "recorder_config.pb.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

namespace hexapod::recorder {

namespace {

namespace fs = std::filesystem;

// On: measured with and without (services/recorder/README.md, "CPU"), the reliable burst is
// recorded ~35 % faster with it at less CPU; the best-effort loop load costs the same.
constexpr bool kGettidCacheDefault = true;

double secondsOption(const std::string& name, const std::string& v) {
  const auto refuse = [&] {
    return dds::UsageError(name + " " + v + ": must be a number of seconds > 0");
  };
  if (v.empty()) throw refuse();
  char* end = nullptr;
  errno = 0;
  const double s = std::strtod(v.c_str(), &end);
  if (errno != 0 || end == nullptr || *end != '\0' || !std::isfinite(s) || s <= 0) throw refuse();
  return s;
}

}  // namespace

const std::vector<dds::ServiceOption>& recorderOptions() {
  using Option = dds::ServiceOption;
  static const std::vector<Option> options = {
      Option::text("--output", "DIR", "Record into DIR; default: the config's output_dir",
                   Option::Kind::Path),
      // min 0 here, and load() refuses 0: "> 0" is not a closed range.
      Option::quantity("--seconds", "TIME",
                       "Stop after this long, e.g. 10s or 5min; default: at SIGINT/SIGTERM",
                       cli::Dimension::Time, 0.0, std::numeric_limits<double>::infinity(), "s"),
  };
  return options;
}

RecorderSettings loadRecorderConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  RecorderSettings s;
  const auto output = args.options.find("--output");
  const auto seconds = args.options.find("--seconds");
  if (output != args.options.end() && output->second.empty())
    throw dds::UsageError("--output: needs a directory");
  if (seconds != args.options.end()) s.max_seconds = secondsOption("--seconds", seconds->second);

  auto f = loadTextProtoFile<config::RecorderConfig>(args.config_file);
  const auto& c = f.message;
  const auto& where = f.where;
  ctx = dds::resolveContext("recorder", args, c.common(), where);
  // The recorder's main thread and its Health participant stay normally scheduled; the
  // priority goes to the recording participant's threads (Recorder's constructor).
  s.realtime_priority = ctx.node.realtime_priority;
  ctx.node.realtime_priority = 0;

  if (!c.reader_profile().empty()) s.reader_profile = c.reader_profile();
  s.files.directory = output != args.options.end() ? output->second : c.output_dir();
  where.check(!s.files.directory.empty(), "output_dir", "missing (directory for the recording)");
  if (!c.file_prefix().empty()) s.files.prefix = c.file_prefix();
  if (c.segment_max_mb() != 0) {
    where.check(c.segment_max_mb() >= 0.01, "segment_max_mb", "must be >= 0.01 MiB");
    s.files.max_segment_bytes = static_cast<std::uint64_t>(c.segment_max_mb() * 1048576.0);
  }
  if (c.has_segment_max_s()) s.files.max_segment_seconds = c.segment_max_s();
  where.check(s.files.max_segment_seconds >= 0, "segment_max_s",
              "must be >= 0 (0: no time rotation)");
  if (c.flush_interval_s() != 0) s.files.flush_interval_s = c.flush_interval_s();
  where.check(s.files.flush_interval_s > 0 && s.files.flush_interval_s <= 10, "flush_interval_s",
              "must be within (0, 10] s");
  if (c.retry_interval_s() != 0) s.retry_interval_s = c.retry_interval_s();
  where.check(s.retry_interval_s > 0, "retry_interval_s", "must be > 0 s");
  if (c.queue_max_samples() != 0) s.queue_max_samples = c.queue_max_samples();
  if (c.has_receive_batch_ms()) s.receive_batch_s = 1e-3 * c.receive_batch_ms();
  where.check(
      std::isfinite(s.receive_batch_s) && s.receive_batch_s >= 0 && s.receive_batch_s <= 0.05,
      "receive_batch_ms", "must be within 0..50 ms (0: no pause)");
  if (c.has_nice()) s.nice = c.nice();
  where.check(s.nice >= -20 && s.nice <= 19, "nice", "must be within -20..19");
  s.gettid_cache = c.has_gettid_cache() ? c.gettid_cache() : kGettidCacheDefault;
  s.include_topics.assign(c.include_topics().begin(), c.include_topics().end());
  s.exclude_topics.assign(c.exclude_topics().begin(), c.exclude_topics().end());
  return s;
}

}  // namespace hexapod::recorder
