#pragma once
// SIGINT / SIGTERM -> stop. blockStopSignals() (call it first thing in main) installs
// async-signal-safe handlers that post a semaphore; onStopSignal() starts a thread that waits
// on it and runs the callback once (a signal that came before is not lost).
#include <functional>

namespace hexapod::dds {

/// Installs the SIGINT/SIGTERM handlers (idempotent). The name is historical: nothing is blocked.
void blockStopSignals();
/// Starts the signal thread; `on_stop` runs on it once SIGINT or SIGTERM has arrived.
void onStopSignal(std::function<void()> on_stop);

}  // namespace hexapod::dds
