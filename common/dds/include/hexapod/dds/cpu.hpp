#pragma once
// Where a process runs: CPU affinity, and the idle poll that keeps a loop CPU from halting.
#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace hexapod::dds {

/// Restricts the calling thread (and the threads it creates afterwards) to `cpus`. Empty: no
/// change, true. False (errno left set) when the kernel refuses, e.g. none of them is online.
bool pinCallingThread(const std::vector<int>& cpus);

/// The CPUs the calling thread may run on now (empty if the kernel does not say).
std::vector<int> allowedCpus();

/// "1", "0,1", "any" -> {1}, {0, 1}, {} (any CPU). Throws std::invalid_argument naming the token.
std::vector<int> parseCpuList(const std::string& s);
std::string formatCpuList(const std::vector<int>& cpus);  ///< "1,3" or "any"

/// One thread per CPU, pinned there at SCHED_IDLE, spinning until destruction. Any runnable
/// thread preempts it at once, so it only fills the CPU's idle time: the CPU then never halts,
/// and a wake-up on it is a local reschedule instead of the host waking a halted vCPU (1-20 ms
/// on a VM without guest halt-polling). Costs the whole CPU.
class IdlePoller {
 public:
  explicit IdlePoller(const std::vector<int>& cpus);
  ~IdlePoller();
  IdlePoller(const IdlePoller&) = delete;
  IdlePoller& operator=(const IdlePoller&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace hexapod::dds
