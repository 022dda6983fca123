#include "hexapod/dds/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <ranges>
#include <stdexcept>
#include <thread>

namespace hexapod::dds {

namespace fs = std::filesystem;

std::string executableDir() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }

namespace {
// The package's layout (docs/package.md): tools in /usr/bin, services in
// /usr/libexec/hexapod, configs in /etc/hexapod; found relative to the executable so that a
// package unpacked into a scratch root (the package test) works the same.
fs::path installedServiceDir() {
  return fs::path(executableDir()).parent_path() / "libexec" / "hexapod";
}
bool installed() {
  std::error_code ec;
  return fs::is_directory(installedServiceDir(), ec);
}
}  // namespace

std::string defaultDeployDir() {
  if (const char* env = std::getenv("HEXAPOD_DEPLOY_DIR")) return env;
  if (installed())
    return (fs::path(executableDir()).parent_path().parent_path() / "etc" / "hexapod").string();
  return (fs::path(HEXAPOD_SOURCE_DIR) / "deploy").string();
}

std::string serviceDir() { return installed() ? installedServiceDir().string() : executableDir(); }

ProcessGroup::~ProcessGroup() { stopAll(); }

pid_t ProcessGroup::spawn(const std::string& name, const std::vector<std::string>& argv,
                          const std::string& output_file) {
  if (argv.empty()) throw std::runtime_error("spawn " + name + ": empty command");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // A restart (hexapod-run --site) replaces the exited child of that name and appends to its
  // output, so the crash that caused it stays readable.
  Child* previous = find(name);
  if (previous && previous->running)
    throw std::runtime_error("spawn " + name + ": already running (pid " +
                             std::to_string(previous->pid) + ")");
  const int open_flags = O_WRONLY | O_CREAT | (previous ? O_APPEND : O_TRUNC);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed for " + name);
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    sigset_t set;
    sigemptyset(&set);
    sigprocmask(SIG_SETMASK, &set, nullptr);
    if (!output_file.empty()) {
      const int fd = open(output_file.c_str(), open_flags, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
    }
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  if (previous)
    *previous = Child{name, pid, true, 0};
  else
    children_.push_back(Child{name, pid, true, 0});
  return pid;
}

std::vector<std::string> ProcessGroup::poll() {
  std::vector<std::string> exited;
  for (auto& c : children_) {
    if (!c.running) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.running = false;
      c.status = status;
      exited.push_back(c.name);
    }
  }
  return exited;
}

Child* ProcessGroup::find(const std::string& name) {
  for (auto& c : children_)
    if (c.name == name) return &c;
  return nullptr;
}

bool ProcessGroup::running(const std::string& name) {
  poll();
  Child* c = find(name);
  return c && c->running;
}

bool ProcessGroup::signal(const std::string& name, int sig) {
  Child* c = find(name);
  if (!c || !c->running) return false;
  return ::kill(c->pid, sig) == 0;
}

int ProcessGroup::exitCode(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.name != name) continue;
    if (c.running) return -1;
    if (WIFEXITED(c.status)) return WEXITSTATUS(c.status);
    if (WIFSIGNALED(c.status)) return 128 + WTERMSIG(c.status);
  }
  return -1;
}

int ProcessGroup::wait(const std::string& name, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    poll();
    Child* c = find(name);
    if (!c) return -1;
    if (!c->running) return exitCode(name);
    if (std::chrono::steady_clock::now() > until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void ProcessGroup::stopAll(std::chrono::milliseconds grace) {
  poll();
  for (const Child& c : std::views::reverse(children_))  // the last started stops first
    if (c.running) ::kill(c.pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  while (
      std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.running; })) {
    if (std::chrono::steady_clock::now() > until) {
      for (auto& c : children_)
        if (c.running) ::kill(c.pid, SIGKILL);
      for (auto& c : children_)
        if (c.running && waitpid(c.pid, &c.status, 0) == c.pid) c.running = false;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    poll();
  }
}

std::string serviceConfig(const SystemOptions& o, const std::string& service) {
  const std::string deploy = o.deploy_dir.empty() ? defaultDeployDir() : o.deploy_dir;
  std::string config = deploy + "/services/" + service + ".pbtxt";
  for (const auto& [name, file] : o.configs)
    if (name == service) config = file;
  return config;
}

std::vector<std::string> serviceCommand(const SystemOptions& o, const std::string& service) {
  const std::string bin = o.bin_dir.empty() ? serviceDir() : o.bin_dir;
  const std::string deploy = o.deploy_dir.empty() ? defaultDeployDir() : o.deploy_dir;
  const std::string profile =
      o.profile_file.empty() ? deploy + "/qos/single_host.xml" : o.profile_file;
  std::vector<std::string> cmd{bin + "/" + service,
                               "--config",
                               serviceConfig(o, service),
                               "--domain",
                               std::to_string(o.domain_id),
                               "--profile",
                               profile,
                               "--clock",
                               toString(o.clock),
                               "--log-dir",
                               o.log_dir,
                               "--log-level",
                               o.log_level};
  if (!o.cpu_plan) cmd.insert(cmd.end(), {"--cpus", "any"});
  if (!o.security_dir.empty()) cmd.insert(cmd.end(), {"--security", o.security_dir});
  for (const auto& [name, arg] : o.extra_args)
    if (name == service) cmd.push_back(arg);
  return cmd;
}

void startSystem(ProcessGroup& group, const SystemOptions& o) {
  if (o.domain_id < 0) throw std::runtime_error("startSystem: no domain id");
  if (o.log_dir.empty()) throw std::runtime_error("startSystem: no log directory");
  fs::create_directories(o.log_dir);
  for (const auto& s : o.services) {
    const auto cmd = serviceCommand(o, s);
    if (!fs::exists(cmd[0]))
      throw std::runtime_error(cmd[0] + " not found: build it first (cmake --build build)");
    group.spawn(s, cmd, o.log_dir + "/" + s + ".out");
  }
}

}  // namespace hexapod::dds

namespace hexapod::dds {

std::string pkiTool() {
  const fs::path here = fs::path(executableDir()) / "hexapod-pki";
  if (::access(here.c_str(), X_OK) == 0) return here.string();
  return (fs::path(HEXAPOD_SOURCE_DIR) / "tools" / "hexapod-pki").string();
}

const std::vector<std::string>& pkiIdentities() {
  static const std::vector<std::string> names = {"hexapod_sim", "encoder_io",  "state_estimator",
                                                 "controller",  "actuator_io", "trajectory_planner",
                                                 "recorder",    "tcs",         "operator",
                                                 "engineering", "injector"};
  return names;
}

int runTool(const std::vector<std::string>& argv, const std::string& output_file) {
  if (argv.empty()) return -1;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    sigset_t set;
    sigemptyset(&set);
    sigprocmask(SIG_SETMASK, &set, nullptr);
    const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

void makeThrowawayPki(const std::string& dir, const std::vector<std::string>& names) {
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace);
  const std::string log = (fs::path(dir) / "hexapod-pki.log").string();
  const std::string tool = pkiTool();
  // The deployed governance and permissions templates, wherever this build's deploy/ is.
  if (!std::getenv("HEXAPOD_SECURITY_TEMPLATES"))
    ::setenv("HEXAPOD_SECURITY_TEMPLATES", (defaultDeployDir() + "/security").c_str(), 1);
  auto run = [&](std::vector<std::string> argv) {
    argv.insert(argv.begin(), tool);
    const int rc = runTool(argv, log);
    if (rc != 0)
      throw std::runtime_error(tool + " " + argv[1] + " failed (exit " + std::to_string(rc) +
                               "): see " + log);
  };
  run({"init", dir});
  for (const auto& n : names) run({"issue", dir, n});
  run({"sign", dir});
}

}  // namespace hexapod::dds
