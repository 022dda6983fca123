#pragma once
// Child processes and their CPU use from /proc, for the benchmarks that run the real system
// (hexapod-bench recorder).
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::bench::proc {

/// ns, wall clock.
std::uint64_t wallNs();
/// This executable.
std::filesystem::path selfExe();
/// The source tree: the first parent of the executable holding deploy/qos/recorder.xml.
std::filesystem::path sourceDir();
/// fork/exec with stdout+stderr to `log`; the child gets SIGTERM if the bench dies.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log);
/// Exit code (128+signal if killed); `cpu_s` = the child's user+system CPU over its life.
/// SIGKILL after `timeout_s` (a child that hangs must not hang the benchmark).
int waitFor(pid_t pid, double* cpu_s = nullptr, double timeout_s = 60);
/// True (and `rc` set) when `pid` has exited; does not block.
bool exited(pid_t pid, int* rc);
/// utime+stime (s) of a /proc/.../stat file; `comm` gets the name between the parentheses.
double statCpu(const std::string& stat_file, std::string* comm = nullptr);
/// utime+stime (s) of process `pid`.
double cpuSeconds(pid_t pid);
/// CPU seconds per thread (tid -> {name, s}).
std::map<int, std::pair<std::string, double>> threadCpu(pid_t pid);
/// The whole file (empty when it cannot be read).
std::string slurp(const std::filesystem::path& f);
/// The 1-minute load average (-1 when unknown).
double loadAverage();

}  // namespace hexapod::bench::proc
