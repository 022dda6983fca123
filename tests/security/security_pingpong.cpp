// security-pingpong: the cost of DDS-Security on the control loop's path, every protection
// level in the same run (docs/security.md, "Sign or encrypt"). A 1 kHz Setpoint from a
// trajectory_planner participant, echoed as an ActuatorCommand by a controller participant in a
// child process, read back by a recorder participant: the deployed permissions, unmodified.
// Modes: plain (no security), none (authentication + access control, no protection), rtps
// (whole RTPS messages signed), sign (every submessage signed), origin (signed with
// receiver-specific MACs too: what the deployed governance gives Setpoint and ActuatorCommand),
// encrypt (submessages and payloads encrypted).
// Segments alternate between modes so machine noise is shared.
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "hexapod/cli/app.hpp"
#include "hexapod/dds/node.hpp"
#include "hexapod/security/security.hpp"

namespace fs = std::filesystem;
namespace hd = hexapod::dds;
namespace msg = hexapod::msg;
namespace sec = hexapod::security;

namespace {

const std::vector<std::string> kModes = {"plain", "none", "rtps", "sign", "origin", "encrypt"};

// Per secure mode: rtps_protection_kind, metadata_protection_kind, data_protection_kind.
struct Protection {
  const char *rtps, *metadata, *data;
};
const std::map<std::string, Protection> kProtection = {
    {"none", {"NONE", "NONE", "NONE"}},
    {"rtps", {"SIGN", "NONE", "NONE"}},
    {"sign", {"NONE", "SIGN", "NONE"}},
    {"origin", {"NONE", "SIGN_WITH_ORIGIN_AUTHENTICATION", "NONE"}},
    {"encrypt", {"NONE", "ENCRYPT", "ENCRYPT"}}};

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void run(const std::string& cmd) {
  if (std::system((cmd + " >/dev/null").c_str()) != 0) throw std::runtime_error("failed: " + cmd);
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

// The PKI of each secure mode (one per governance) and one profiles file with "plain" and
// "<mode>.<identity>" participant profiles.
std::string prepare(const fs::path& dir) {
  const std::string tool = HEXAPOD_PKI_TOOL;
  const fs::path src = HEXAPOD_SOURCE_DIR;
  run(tool + " init " + (dir / "base").string());
  for (const char* n : {"trajectory_planner", "controller", "recorder"})
    run(tool + " issue " + (dir / "base").string() + " " + n);
  const std::string governance = readText(src / "deploy/security/governance.xml");
  std::string xml = readText(src / "deploy/qos/single_host.xml");
  const std::string open = "<participant profile_name=\"hexapod.participant\">";
  const std::size_t a = xml.find(open);
  const std::string base = xml.substr(a, xml.find("</participant>", a) + 14 - a);
  std::string extra;
  for (const auto& [mode, prot] : kProtection) {
    std::string g = governance;
    replaceAll(g, "<rtps_protection_kind>NONE</rtps_protection_kind>",
               std::string("<rtps_protection_kind>") + prot.rtps + "</rtps_protection_kind>");
    // Every topic rule of the deployed governance gets the mode's protection.
    for (const char* deployed : {"SIGN_WITH_ORIGIN_AUTHENTICATION", "SIGN"})
      replaceAll(
          g, std::string("<metadata_protection_kind>") + deployed + "</metadata_protection_kind>",
          std::string("<metadata_protection_kind>") + prot.metadata +
              "</metadata_protection_kind>");
    replaceAll(g, "<data_protection_kind>NONE</data_protection_kind>",
               std::string("<data_protection_kind>") + prot.data + "</data_protection_kind>");
    const fs::path pki = dir / mode;
    fs::copy(dir / "base", pki, fs::copy_options::recursive);
    std::ofstream(dir / ("governance_" + mode + ".xml")) << g;
    run(tool + " sign " + pki.string() + " --governance " +
        (dir / ("governance_" + mode + ".xml")).string());
    for (const char* n : {"trajectory_planner", "controller", "recorder"}) {
      std::string p = base;
      const std::string name = mode + "." + n;
      p.replace(0, open.size(), "<participant profile_name=\"" + name + "\">");
      extra += "  " + sec::withSecurity(p, name, sec::identityFiles(pki.string(), n)) + "\n";
    }
  }
  xml.insert(xml.rfind("</profiles>"), extra);
  const std::string file = (dir / "profiles.xml").string();
  std::ofstream(file) << xml;
  return file;
}

std::string profileOf(const std::string& mode, const std::string& identity) {
  return mode == "plain" ? "hexapod.participant" : mode + "." + identity;
}

// CPU time (user + system) of this process and of `child`, s; /proc's ticks (10 ms) are fine
// over a segment of seconds.
double cpuSeconds(pid_t child) {
  rusage self{};
  ::getrusage(RUSAGE_SELF, &self);
  double s = static_cast<double>(self.ru_utime.tv_sec + self.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(self.ru_utime.tv_usec + self.ru_stime.tv_usec);
  std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return s + static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct Segment {
  std::vector<double> rtt_us;
  long sent = 0;
  double cpu_s = 0;  // both processes
};

// The controller side, in a child process: echoes each Setpoint as an ActuatorCommand until its
// stdin pipe closes.
[[noreturn]] void ponger(const std::string& profiles, int domain, const std::string& mode, int fd) {
  {
    hd::Node node(hd::NodeOptions(domain, profiles, profileOf(mode, "controller"), "controller"));
    auto writer = node.writer<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kLoop);
    std::mutex m;
    msg::ActuatorCommand cmd;
    auto reader = node.reader<msg::Setpoint>(
        hd::topic::kSetpoint, hd::qos::kLoop, [&](const msg::Setpoint& s, const auto&) {
          std::lock_guard<std::mutex> lock(m);
          cmd.header().source_seq(s.header().source_seq());
          cmd.header().source_time_ns(s.header().source_time_ns());
          writer->write(cmd);
        });
    char c;
    while (::read(fd, &c, 1) > 0) {
    }
  }
  ::_exit(0);
}

// The planner and recorder side, in a child process too: Fast DDS numbers a process's
// participants up from 0, and a long-lived process would soon pass the 32 ports the profiles'
// initial peers cover.
Segment pinger(const std::string& profiles, int domain, const std::string& mode, double seconds,
               pid_t pid) {
  Segment out;
  double cpu0 = 0;
  {
    hd::Node planner(
        hd::NodeOptions(domain, profiles, profileOf(mode, "trajectory_planner"), "planner"));
    hd::Node recorder(hd::NodeOptions(domain, profiles, profileOf(mode, "recorder"), "recorder"));
    std::mutex m;
    std::atomic<bool> measuring{false};
    std::atomic<unsigned long long> first{0};
    auto reader = recorder.reader<msg::ActuatorCommand>(
        hd::topic::kActuatorCommand, hd::qos::kLoop,
        [&](const msg::ActuatorCommand& c, const auto&) {
          // Only the echoes of the samples sent while measuring.
          if (!measuring || c.header().source_seq() < first) return;
          const double rtt = 1e-3 * static_cast<double>(hd::wallNs() - c.header().source_time_ns());
          std::lock_guard<std::mutex> lock(m);
          out.rtt_us.push_back(rtt);
        });
    auto writer = planner.writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop);
    msg::Setpoint s;
    timespec next{};
    ::clock_gettime(CLOCK_MONOTONIC, &next);
    const long total = static_cast<long>(seconds * 1000);
    // Until both hops match (the secure handshakes) and 300 samples of warm-up, then measure.
    long warm = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (long i = 0; out.sent < total; ++i) {
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000) {
        next.tv_nsec -= 1000000000;
        ++next.tv_sec;
      }
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      s.header().source_seq(static_cast<unsigned long long>(i));
      s.header().source_time_ns(hd::wallNs());
      writer->write(s);
      if (!measuring) {
        if (writer->matched() > 0 && reader->matched() > 0 && ++warm >= 300) {
          first = static_cast<unsigned long long>(i + 1);
          cpu0 = cpuSeconds(pid);
          measuring = true;
        }
        if (std::chrono::steady_clock::now() > give_up)
          throw std::runtime_error(mode + ": the echo never matched (20 s)");
      } else {
        ++out.sent;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    measuring = false;
    out.cpu_s = cpuSeconds(pid) - cpu0;
  }
  return out;
}

bool readAll(int fd, void* data, std::size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t got = ::read(fd, p, n);
    if (got <= 0) return false;
    p += got;
    n -= static_cast<std::size_t>(got);
  }
  return true;
}

void writeAll(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t put = ::write(fd, p, n);
    if (put <= 0) return;
    p += put;
    n -= static_cast<std::size_t>(put);
  }
}

Segment segment(const std::string& profiles, int domain, const std::string& mode, double seconds) {
  int to_ponger[2], from_pinger[2];
  if (::pipe(to_ponger) != 0 || ::pipe(from_pinger) != 0) throw std::runtime_error("pipe failed");
  const pid_t pong = ::fork();
  if (pong < 0) throw std::runtime_error("fork failed");
  if (pong == 0) {
    ::close(to_ponger[1]);
    ponger(profiles, domain, mode, to_ponger[0]);
  }
  ::close(to_ponger[0]);
  const pid_t ping = ::fork();
  if (ping < 0) throw std::runtime_error("fork failed");
  if (ping == 0) {
    ::close(from_pinger[0]);
    long sent = -1;
    try {
      const Segment s = pinger(profiles, domain, mode, seconds, pong);
      sent = s.sent;
      const std::size_t n = s.rtt_us.size();
      writeAll(from_pinger[1], &sent, sizeof sent);
      writeAll(from_pinger[1], &s.cpu_s, sizeof s.cpu_s);
      writeAll(from_pinger[1], &n, sizeof n);
      writeAll(from_pinger[1], s.rtt_us.data(), n * sizeof(double));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "security-pingpong: %s\n", e.what());
      writeAll(from_pinger[1], &sent, sizeof sent);
    }
    ::_exit(0);
  }
  ::close(from_pinger[1]);
  Segment out;
  std::size_t n = 0;
  const bool ok =
      readAll(from_pinger[0], &out.sent, sizeof out.sent) && out.sent >= 0 &&
      readAll(from_pinger[0], &out.cpu_s, sizeof out.cpu_s) &&
      readAll(from_pinger[0], &n, sizeof n) &&
      (out.rtt_us.resize(n), readAll(from_pinger[0], out.rtt_us.data(), n * sizeof(double)));
  ::close(from_pinger[0]);
  ::close(to_ponger[1]);
  int status = 0;
  ::waitpid(ping, &status, 0);
  ::waitpid(pong, &status, 0);
  if (!ok) throw std::runtime_error(mode + ": the measuring process failed");
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "The cost of DDS-Security on a 1 kHz Setpoint -> ActuatorCommand ping-pong: plain, "
      "authenticated without protection, signed, encrypted, in the same run");
  hexapod::cli::applyConventions(app);
  int domain = 95;
  double seconds = 3;
  int rounds = 2;
  hexapod::cli::addDomain(app, domain,
                          "first DDS domain id (modes alternate between this and the next)");
  hexapod::cli::addQuantity(app, "--segment", seconds, hexapod::cli::Dimension::Time,
                            "measured time of one mode in one round", {0, 1, 600, "s"});
  app.add_option("--rounds", rounds, "rounds (each runs every mode once, in turn)")
      ->check(CLI::Range(1, 100));
  if (auto rc = hexapod::cli::parse(app, argc, argv)) return *rc;
  if (domain > 231) {
    std::fprintf(stderr, "--domain %d: needs 2 domains, at most 231\n", domain);
    return hexapod::cli::kExitUsage;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("hexapod-pingpong-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  nlohmann::ordered_json result;
  try {
    const std::string profiles = prepare(dir);
    std::map<std::string, Segment> all;
    for (int r = 0; r < rounds; ++r)
      for (std::size_t m = 0; m < kModes.size(); ++m) {
        // Two domains in turn: a segment never meets the last one's leftovers.
        Segment s = segment(profiles, domain + static_cast<int>(m % 2), kModes[m], seconds);
        Segment& acc = all[kModes[m]];
        acc.rtt_us.insert(acc.rtt_us.end(), s.rtt_us.begin(), s.rtt_us.end());
        acc.sent += s.sent;
        acc.cpu_s += s.cpu_s;
      }
    std::printf("%-8s %8s %8s %8s %9s %8s %12s\n", "mode", "p50_us", "p90_us", "p99_us", "in_1ms",
                "lost", "cpu_us/exch");
    for (const std::string& mode : kModes) {
      const Segment& s = all[mode];
      const auto in_time =
          std::count_if(s.rtt_us.begin(), s.rtt_us.end(), [](double v) { return v <= 1000; });
      const double frac = s.sent ? static_cast<double>(in_time) / static_cast<double>(s.sent) : 0;
      const long lost = s.sent - static_cast<long>(s.rtt_us.size());
      const double cpu = s.sent ? 1e6 * s.cpu_s / static_cast<double>(s.sent) : 0;
      std::printf("%-8s %8.0f %8.0f %8.0f %9.4f %8ld %12.1f\n", mode.c_str(),
                  percentile(s.rtt_us, 0.5), percentile(s.rtt_us, 0.9), percentile(s.rtt_us, 0.99),
                  frac, lost, cpu);
      result[mode] = {{"rtt_us_p50", percentile(s.rtt_us, 0.5)},
                      {"rtt_us_p99", percentile(s.rtt_us, 0.99)},
                      {"in_time_fraction", frac},
                      {"lost", lost},
                      {"cpu_us_per_exchange", cpu}};
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "security-pingpong: %s\n", e.what());
    fs::remove_all(dir);
    return 1;
  }
  fs::remove_all(dir);
  std::printf("%s\n", result.dump().c_str());
  return 0;
}
