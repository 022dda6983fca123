#include "hexapod/dds/cpu.hpp"

#include <pthread.h>
#include <sched.h>

#include <fmt/format.h>

#include <stdexcept>

namespace hexapod::dds {

bool pinCallingThread(const std::vector<int>& cpus) {
  if (cpus.empty()) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus)
    if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

std::vector<int> allowedCpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

std::vector<int> parseCpuList(const std::string& s) {
  std::vector<int> cpus;
  if (s == "any") return cpus;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    const std::string tok = s.substr(pos, comma - pos);
    std::size_t used = 0;
    int c = -1;
    try {
      c = std::stoi(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (tok.empty() || used != tok.size() || c < 0 || c >= CPU_SETSIZE)
      throw std::invalid_argument(fmt::format(
          "CPU list \"{}\": \"{}\" is not a CPU number 0..{} (or the whole list \"any\")", s, tok,
          CPU_SETSIZE - 1));
    cpus.push_back(c);
    pos = comma + 1;
  }
  return cpus;
}

std::string formatCpuList(const std::vector<int>& cpus) {
  if (cpus.empty()) return "any";
  std::string s;
  for (int c : cpus) s += (s.empty() ? "" : ",") + std::to_string(c);
  return s;
}

IdlePoller::IdlePoller(const std::vector<int>& cpus) {
  for (int c : cpus) {
    threads_.emplace_back([this, c] {
      const bool pinned = pinCallingThread({c});
      sched_param sp{};
      const bool idle = pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp) == 0;
      if (!pinned || !idle) return;  // spinning unpinned or above SCHED_IDLE would steal CPU
      while (!stop_.load(std::memory_order_relaxed)) __builtin_ia32_pause();
    });
  }
}

IdlePoller::~IdlePoller() {
  stop_ = true;
  for (auto& t : threads_) t.join();
}

}  // namespace hexapod::dds
