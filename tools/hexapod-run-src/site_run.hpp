#pragma once
// hexapod-run --site FILE --host NAME: one host's share of a site (docs/deployment.md).
#include "options.hpp"

#include <atomic>

namespace hexapod::run {

/// Generates the host's profiles into the run dir, waits for its interface, starts its
/// discovery server and services and restarts any that exits (backoff.hpp), until SIGINT /
/// SIGTERM or --hold. Returns the exit code (0 stopped, 1 failed to start).
int runSite(Options& o, const std::atomic<bool>& stop);

}  // namespace hexapod::run
