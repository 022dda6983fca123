#pragma once
// hexapod-bench recorder's pieces (recorder.cpp runs them): reading a recording back, and the
// burst, a child process publishing as fast as it can into a recorder of its own.
#include "hexapod/telemetry/gaps.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace hexapod::bench::rec {

struct WriterTally {
  std::string topic;
  bool reliable = false;
};

/// A recording read back: every writer's sequence numbers checked.
struct Recorded {
  std::uint64_t samples = 0, gaps = 0, missing = 0, head_missed = 0, read_issues = 0;
  std::uint64_t ev_gap = 0, ev_lost = 0, ev_dropped = 0;  // the recorder's own events
  telemetry::GapTracker seq;
  std::map<std::string, WriterTally> writers;  // guid -> topic (writers with samples)
};
Recorded readRecording(const std::string& dir);

struct BurstResult {
  double seconds = 0, cpu_fraction = 0;
  std::uint64_t sent = 0, failed = 0, recorded = 0, lost = 0;
  int recorder_rc = -1;
};
/// A recorder on `domain` with `config`, and the burst child (this executable, `recorder
/// --child-burst`) publishing for `seconds`; files in `dir`.
BurstResult runBurst(const std::filesystem::path& dir, double seconds, int domain,
                     const std::filesystem::path& config);
/// The burst child: one reliable keep-all writer (deploy/qos/recorder.xml replay.writer)
/// publishing SensorLengths for `seconds`; writes "seconds sent failed" to `result_file`.
int runBurstPublisher(int domain, double seconds, const std::string& result_file);

}  // namespace hexapod::bench::rec
