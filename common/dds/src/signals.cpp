#include "hexapod/dds/signals.hpp"

#include <csignal>
#include <pthread.h>
#include <thread>

namespace hexapod::dds {

namespace {
sigset_t stopSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

void blockStopSignals() {
  const sigset_t set = stopSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void onStopSignal(std::function<void()> on_stop) {
  std::thread([cb = std::move(on_stop)] {
    const sigset_t set = stopSet();
    int sig = 0;
    if (sigwait(&set, &sig) == 0) cb();
  }).detach();
}

}  // namespace hexapod::dds
