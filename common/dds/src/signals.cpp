#include "hexapod/dds/signals.hpp"

#include <semaphore.h>
#include <signal.h>

#include <atomic>
#include <thread>

namespace hexapod::dds {

namespace {
sem_t g_sem;
std::atomic<bool> g_installed{false};

extern "C" void onSignal(int) {
  sem_post(&g_sem);  // async-signal-safe
}
}  // namespace

void blockStopSignals() {
  // Handlers rather than a blocked mask: Fast DDS may start threads before main() whose mask
  // we do not control; a handler works whichever thread the kernel picks.
  if (g_installed.exchange(true)) return;
  sem_init(&g_sem, 0, 0);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void onStopSignal(std::function<void()> on_stop) {
  blockStopSignals();
  std::thread([cb = std::move(on_stop)] {
    while (sem_wait(&g_sem) != 0) {
    }
    cb();
  }).detach();
}

}  // namespace hexapod::dds
