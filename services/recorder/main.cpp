// recorder: records every topic of a DDS domain to disk. See README.md.
//   recorder --config FILE [--domain N] [--profile XML]... [--output DIR] [--idl PATH]...
//            [--include GLOB]... [--exclude GLOB]... [--seconds S] [--log-level LEVEL]
// Exit codes: 0 ok, 1 run-time error (e.g. the recording could not be written), 2 usage,
// 3 configuration file, 4 DDS setup.
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <spdlog/spdlog.h>
#include <optional>
#include <thread>

#include "hexapod/config/text_proto.hpp"
#include "recorder.hpp"
#include "recorder_config.pb.h"

namespace {

namespace fs = std::filesystem;
using hexapod::recorder::Recorder;
using hexapod::recorder::RecorderSettings;

struct Args {
  std::string config;
  int domain = -1;
  std::vector<std::string> profiles, idl, include, exclude;
  std::string output, log_level;
  double seconds = 0;
  std::optional<int> nice;
  std::optional<int> rt_priority;
};

void usage() {
  std::fprintf(stderr,
               "usage: recorder --config FILE [--domain N] [--profile XML]... [--output DIR]\n"
               "                [--idl PATH]... [--include GLOB]... [--exclude GLOB]...\n"
               "                [--seconds S] [--nice N] [--rt-priority N] [--log-level LEVEL]\n");
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    try {
      if (k == "--config") a.config = v;
      else if (k == "--domain") a.domain = std::stoi(v);
      else if (k == "--profile") a.profiles.push_back(v);
      else if (k == "--output") a.output = v;
      else if (k == "--idl") a.idl.push_back(v);
      else if (k == "--include") a.include.push_back(v);
      else if (k == "--exclude") a.exclude.push_back(v);
      else if (k == "--seconds") a.seconds = std::stod(v);
      else if (k == "--log-level") a.log_level = v;
      else if (k == "--nice") a.nice = std::stoi(v);
      else if (k == "--rt-priority") a.rt_priority = std::stoi(v);
      else return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return !a.config.empty();
}

std::string relativeTo(const std::string& config, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::absolute(config).parent_path() / p).lexically_normal().string();
}

RecorderSettings settingsFrom(const Args& a) {
  auto f = hexapod::loadTextProtoFile<hexapod::config::RecorderConfig>(a.config);
  const auto& c = f.message;
  auto& where = f.where;
  RecorderSettings s;
  if (a.domain >= 0) {
    s.domain_id = a.domain;
  } else {
    where.check(c.has_domain_id(), "domain_id", "missing (DDS domain id 0..232)");
    s.domain_id = static_cast<int>(c.domain_id());
  }
  if (s.domain_id < 0 || s.domain_id > 232) where.fail("domain_id", "DDS domain id outside 0..232");
  if (!a.profiles.empty()) {
    for (const auto& p : a.profiles) s.profile_files.push_back(fs::absolute(p).string());
  } else {
    where.check(c.qos_profile_files_size() > 0, "qos_profile_files", "missing (Fast DDS XML profiles)");
    for (int i = 0; i < c.qos_profile_files_size(); ++i) {
      const std::string p = relativeTo(a.config, c.qos_profile_files(i));
      where.check(fs::is_regular_file(p), "qos_profile_files[" + std::to_string(i) + "]", "file not found: " + p);
      s.profile_files.push_back(p);
    }
  }
  if (!c.participant_profile().empty()) s.participant_profile = c.participant_profile();
  if (!c.reader_profile().empty()) s.reader_profile = c.reader_profile();
  if (!c.health_writer_profile().empty()) s.health_writer_profile = c.health_writer_profile();
  if (!c.health_topic().empty()) s.health_topic = c.health_topic();
  if (c.heartbeat_hz() != 0) s.heartbeat_hz = c.heartbeat_hz();
  where.check(s.heartbeat_hz >= 0.1 && s.heartbeat_hz <= 100, "heartbeat_hz", "must be within 0.1..100 Hz");

  s.files.directory = !a.output.empty() ? a.output : c.output_dir();
  where.check(!s.files.directory.empty(), "output_dir", "missing (directory for the recording)");
  if (!c.file_prefix().empty()) s.files.prefix = c.file_prefix();
  if (c.segment_max_mb() != 0) {
    where.check(c.segment_max_mb() >= 0.01, "segment_max_mb", "must be >= 0.01 MiB");
    s.files.max_segment_bytes = static_cast<std::uint64_t>(c.segment_max_mb() * 1048576.0);
  }
  if (c.has_segment_max_s()) s.files.max_segment_seconds = c.segment_max_s();
  where.check(s.files.max_segment_seconds >= 0, "segment_max_s", "must be >= 0 (0: no time rotation)");
  if (c.flush_interval_s() != 0) s.files.flush_interval_s = c.flush_interval_s();
  where.check(s.files.flush_interval_s > 0 && s.files.flush_interval_s <= 10, "flush_interval_s",
              "must be within (0, 10] s");
  if (c.retry_interval_s() != 0) s.retry_interval_s = c.retry_interval_s();
  where.check(s.retry_interval_s > 0, "retry_interval_s", "must be > 0 s");
  if (c.queue_max_samples() != 0) s.queue_max_samples = c.queue_max_samples();
  if (c.has_receive_batch_ms()) s.receive_batch_s = 1e-3 * c.receive_batch_ms();
  if (!std::isfinite(s.receive_batch_s) || s.receive_batch_s < 0 || s.receive_batch_s > 0.05)
    where.fail("receive_batch_ms", "must be within 0..50 ms (0: no pause)");
  s.nice = a.nice ? *a.nice : c.has_nice() ? c.nice() : -10;
  if (s.nice < -20 || s.nice > 19) where.fail("nice", "must be within -20..19");
  s.realtime_priority = a.rt_priority ? *a.rt_priority : c.has_realtime_priority() ? c.realtime_priority() : 5;
  if (s.realtime_priority < 0 || s.realtime_priority > 99) where.fail("realtime_priority", "must be within 0..99 (0: normal scheduling)");
  for (int i = 0; i < c.idl_paths_size(); ++i) {
    const std::string p = relativeTo(a.config, c.idl_paths(i));
    where.check(fs::exists(p), "idl_paths[" + std::to_string(i) + "]", "not found: " + p);
    s.idl_paths.push_back(p);
  }
  for (const auto& p : a.idl) s.idl_paths.push_back(p);
  s.include_topics.assign(c.include_topics().begin(), c.include_topics().end());
  s.exclude_topics.assign(c.exclude_topics().begin(), c.exclude_topics().end());
  for (const auto& p : a.include) s.include_topics.push_back(p);
  for (const auto& p : a.exclude) s.exclude_topics.push_back(p);
  const std::string level = !a.log_level.empty() ? a.log_level : c.log_level().empty() ? "info" : c.log_level();
  spdlog::set_level(spdlog::level::from_str(level));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    usage();
    return 2;
  }
  // Stop signals go to one thread (blocked here, before Fast DDS starts its threads); a file
  // size limit must give EFBIG (a clear error), not kill the process.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  ::signal(SIGXFSZ, SIG_IGN);
  ::signal(SIGPIPE, SIG_IGN);

  RecorderSettings settings;
  try {
    settings = settingsFrom(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recorder: %s\n", e.what());
    return 3;
  }
  // Before any thread exists: every thread (Fast DDS's included) inherits the nice value.
  errno = 0;
  const int current = ::getpriority(PRIO_PROCESS, 0);
  if (errno == 0 && current != settings.nice && ::setpriority(PRIO_PROCESS, 0, settings.nice) != 0) {
    spdlog::warn("recorder: cannot set nice {} ({}): running at nice {}, samples may be lost under load",
                 settings.nice, std::strerror(errno), current);
  }
  std::unique_ptr<Recorder> rec;
  try {
    rec = std::make_unique<Recorder>(settings);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recorder: %s\n", e.what());
    return 4;
  }
  std::thread([&rec, set] {
    int sig = 0;
    sigwait(&set, &sig);
    spdlog::info("recorder: signal {}, stopping", sig);
    rec->stop();
  }).detach();
  rec->run(args.seconds);
  const auto s = rec->summary();
  const int rc = s.error.empty() ? 0 : 1;
  // The recording is complete and closed here. Deleting the DDS entities can lock up inside
  // Fast DDS 2.9.1 (seen once under heavy load, see Recorder::run): do not hang on it.
  std::thread([rc] {
    std::this_thread::sleep_for(std::chrono::seconds(10));
    std::fprintf(stderr, "recorder: Fast DDS did not shut down within 10 s; exiting (the recording is complete)\n");
    std::fflush(stderr);
    std::_Exit(rc);
  }).detach();
  rec.reset();
  return rc;
}
