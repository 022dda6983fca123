#include "process.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hexapod::bench::proc {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::uint64_t wallNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

fs::path selfExe() { return fs::read_symlink("/proc/self/exe"); }

fs::path sourceDir() {
  for (fs::path p = selfExe().parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (fs::exists(p / "deploy" / "qos" / "recorder.xml")) return p;
  }
  throw std::runtime_error("cannot find the source tree (deploy/qos/recorder.xml) above " +
                           selfExe().string());
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  if (!fs::exists(argv[0])) throw std::runtime_error(argv[0] + " not found: build it first");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      ::dup2(::fileno(f), 1);
      ::dup2(::fileno(f), 2);
    }
    std::vector<char*> a;
    a.reserve(argv.size() + 1);
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid;
}

int waitFor(pid_t pid, double* cpu_s, double timeout_s) {
  int status = 0;
  struct rusage ru {};
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (::wait4(pid, &status, WNOHANG, &ru) == 0) {
    if (Clock::now() > until) {
      fmt::print(stderr, "bench recorder: pid {} did not exit within {:.0f} s: SIGKILL\n",
                 static_cast<int>(pid), timeout_s);
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &ru);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (cpu_s) {
    *cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool exited(pid_t pid, int* rc) {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) != pid) return false;
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

double statCpu(const std::string& stat_file, std::string* comm) {
  std::ifstream in(stat_file);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto open = s.find('('), close = s.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return 0.0;
  if (comm) *comm = s.substr(open + 1, close - open - 1);
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 14, 15 (1-based) are utime, stime
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double cpuSeconds(pid_t pid) { return statCpu("/proc/" + std::to_string(pid) + "/stat"); }

std::map<int, std::pair<std::string, double>> threadCpu(pid_t pid) {
  std::map<int, std::pair<std::string, double>> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::string comm;
    const double s = statCpu((e.path() / "stat").string(), &comm);
    out[std::stoi(e.path().filename().string())] = {comm, s};
  }
  return out;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

double loadAverage() {
  double one = -1;
  std::ifstream("/proc/loadavg") >> one;
  return one;
}

}  // namespace hexapod::bench::proc
