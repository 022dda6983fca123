#pragma once
// SIGINT / SIGTERM -> stop. blockStopSignals() must run in main() before any thread exists
// (Fast DDS threads then inherit the mask); a dedicated thread sigwait()s and calls the
// registered callback once.
#include <functional>

namespace hexapod::dds {

/// Blocks SIGINT and SIGTERM in the calling thread (and every thread created after).
void blockStopSignals();
/// Starts the signal thread; `on_stop` runs on it when SIGINT or SIGTERM arrives.
/// Call once; the thread is detached and lives until the process exits.
void onStopSignal(std::function<void()> on_stop);

}  // namespace hexapod::dds
