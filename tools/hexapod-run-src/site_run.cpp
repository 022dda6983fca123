// hexapod-run --site: the host's profiles from the site, its discovery server, its services,
// and a supervisor that restarts whatever exits (with back-off). It creates no DDS participant
// of its own: the services report their Health, this reports restarts in its log
// (<run dir>/hexapod-run.log) and each child's PID in <run dir>/<name>.pid.
#include "site_run.hpp"

#include "backoff.hpp"
#include "hexapod/config/site_config.hpp"
#include "hexapod/config/site_profiles.hpp"
#include "hexapod/dds/launcher.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace hexapod::run {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// True when `ifname` carries `address` and is UP and RUNNING. Fast DDS reads the interfaces
/// once, at participant creation, and announces only loopback when the link is not RUNNING
/// yet (docs/architecture.md, "Two hosts", tells that story): nothing starts before.
bool interfaceReady(const std::string& ifname, const std::string& address) {
  ifaddrs* ifa = nullptr;
  if (getifaddrs(&ifa) != 0) return false;
  bool ok = false;
  for (const ifaddrs* i = ifa; i && !ok; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET || ifname != i->ifa_name) continue;
    char a[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, a, sizeof a);
    ok = address == a && (i->ifa_flags & IFF_UP) && (i->ifa_flags & IFF_RUNNING);
  }
  freeifaddrs(ifa);
  return ok;
}

struct Supervised {
  std::vector<std::string> argv;
  Clock::time_point started{};
  Clock::time_point restart_at{};
  bool waiting = false;
  Backoff backoff;
};

/// The identity directory of this host: the site's (secure site), throw-away ones (--secure on
/// a plain one-host site), or none (plain, loudly).
std::string siteSecurity(const site::SiteDescription& plan, const site::SiteHost& host,
                         const Options& o) {
  if (plan.secure) {
    spdlog::info("DDS-Security: the site's identities in {}", host.pki_dir);
    return host.pki_dir;
  }
  if (o.secure) {
    if (plan.hosts.size() > 1)
      throw std::runtime_error(
          "--secure with a site of several hosts: their identities must come from one CA, give "
          "the site a security { pki_dir: ... } (tools/hexapod-pki) instead of throw-away ones");
    const std::string dir = o.log_dir + "/pki";
    dds::makeThrowawayPki(dir, dds::pkiIdentities());
    spdlog::info("DDS-Security: throw-away identities in {}", dir);
    return dir;
  }
  const char* line =
      "PLAIN DDS: the site's security is plain (no authentication, no access control: any "
      "process on the network can read and move the hexapod)";
  fmt::print(stderr, "hexapod-run: WARNING: {}\n", line);
  spdlog::warn("{}", line);
  return {};
}

}  // namespace

int runSite(Options& o, const std::atomic<bool>& stop) {
  site::SiteDescription plan = site::loadSite(o.site);
  const site::SiteHost& host = plan.host(o.host);
  const std::string deploy = dds::defaultDeployDir();
  const std::string profile = o.log_dir + "/profiles_" + host.name + ".xml";
  const std::string pki = siteSecurity(plan, host, o);
  plan.secure = !pki.empty();  // the profiles of a secure run (also --secure on a plain site)
  {
    const std::string xml = site::siteProfilesXml(
        plan, host.name,
        {readFile(deploy + "/qos/single_host.xml"), readFile(deploy + "/qos/recorder.xml")});
    std::ofstream out(profile);
    out << xml;
    if (!out) throw std::runtime_error("cannot write " + profile);
  }
  spdlog::info("site {} ({}), host {} ({}, {} on {}), domain {}, {} clock, profiles {}", plan.name,
               o.site, host.name, host.role, host.address, host.interface, o.domain, o.clock,
               profile);

  const auto until_if = Clock::now() + std::chrono::seconds(10);
  while (!interfaceReady(host.interface, host.address)) {
    if (Clock::now() > until_if || stop) {
      spdlog::error("interface {} with address {} is not up and running after 10 s", host.interface,
                    host.address);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  // The server: what `fastdds discovery -i ID -l ADDR -p PORT -x PROFILE@FILE` runs (the Python
  // wrapper is left out so that the PID signalled is the server's own). The profile lists the
  // other hosts' servers: the servers connect to each other and exchange their clients.
  std::map<std::string, Supervised> sup;
  std::vector<std::string> order;
  const std::string server_exe = "/usr/bin/fast-discovery-server";
  if (plan.secure) {
    // A secure site discovers without a server (site_profiles.cpp says why).
  } else if (!fs::exists(server_exe)) {
    throw std::runtime_error(server_exe + " not found (Debian package fastdds-tools)");
  } else {
    sup["discovery_server"].argv = {server_exe,
                                    "-i",
                                    std::to_string(host.server_id),
                                    "-l",
                                    host.address,
                                    "-p",
                                    std::to_string(host.discovery_port),
                                    "-x",
                                    "hexapod.server@" + profile};
    order.push_back("discovery_server");
  }

  dds::SystemOptions so;
  so.domain_id = o.domain;
  so.log_dir = o.log_dir;
  so.clock = dds::parseClockMode(o.clock);
  so.log_level = o.log_level;
  so.cpu_plan = o.cpu_plan;
  so.profile_file = profile;
  so.security_dir = pki;
  const std::string console_url_file = o.log_dir + "/console.url";
  for (const auto& s : host.services) {
    dds::SystemOptions sso = so;
    if (s == "hexapod-console") sso.configs = {{s, deploy + "/services/console.pbtxt"}};
    auto cmd = dds::serviceCommand(sso, s);
    if (!fs::exists(cmd[0]))
      throw std::runtime_error(cmd[0] + " not found: build it first (cmake --build build)");
    cmd.insert(cmd.end(), {"--clock-offset-warn", fmt::format("{}s", plan.clock_offset_warn_s)});
    if (s == "recorder")
      cmd.insert(cmd.end(), {"--output", fs::absolute(plan.recordings_dir).string()});
    if (s == "hexapod-console") {
      // The operator console on this host's site address (loopback on a one-host site, the
      // dome network's otherwise), listing the site's recordings. Its URL: console.url.
      if (o.console_port <= 0) continue;
      cmd.insert(cmd.end(), {"--bind", host.address, "--port", std::to_string(o.console_port),
                             "--recordings", fs::absolute(plan.recordings_dir).string()});
      // Secure: it commands for the operator on the page (docs/security.md: who commands).
      if (!pki.empty()) cmd.insert(cmd.end(), {"--identity", "operator"});
      std::error_code ec;
      fs::remove(console_url_file, ec);
    }
    for (const auto& [name, prio] : o.rt_priorities)
      if (name == s) cmd.insert(cmd.end(), {"--rt-priority", std::to_string(prio)});
    sup[s].argv = cmd;
    order.push_back(s);
  }

  dds::ProcessGroup group;
  auto start = [&](const std::string& name) {
    Supervised& s = sup[name];
    const pid_t pid = group.spawn(name, s.argv, o.log_dir + "/" + name + ".out");
    s.started = Clock::now();
    s.waiting = false;
    std::ofstream(o.log_dir + "/" + name + ".pid") << pid << "\n";
    return pid;
  };
  for (const auto& name : order) {
    spdlog::info("start {} (pid {})", name, start(name));
    // Clients find a server that starts later too, but a first answer at once saves the
    // 250 ms announcement period on every participant.
    if (name == "discovery_server") std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }

  const auto t_end = o.hold ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(o.hold_s))
                            : Clock::time_point::max();
  bool console_url_shown = !sup.count("hexapod-console");
  while (!stop && Clock::now() < t_end) {
    if (!console_url_shown) {
      std::ifstream in(console_url_file);
      std::string url;
      if (in && std::getline(in, url) && !url.empty()) {
        fmt::print("operator console: {} (also in {})\n", url, console_url_file);
        std::fflush(stdout);
        console_url_shown = true;
      }
    }
    for (const auto& name : group.poll()) {
      Supervised& s = sup[name];
      const double up = std::chrono::duration<double>(Clock::now() - s.started).count();
      const double delay = s.backoff.onExit(up);
      spdlog::error(
          "{} exited with code {} after {:.1f} s (see {}/{}.out): restart #{} in {:.1f} s", name,
          group.exitCode(name), up, o.log_dir, name, s.backoff.restarts(), delay);
      s.waiting = true;
      s.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(delay));
    }
    for (const auto& name : order) {
      Supervised& s = sup[name];
      if (s.waiting && Clock::now() >= s.restart_at)
        spdlog::warn("restart {} (pid {})", name, start(name));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  spdlog::info("stopping host {}", host.name);
  group.stopAll();
  for (const auto& c : group.children())
    spdlog::info("{} exit {} ({} restarts)", c.name, group.exitCode(c.name),
                 sup[c.name].backoff.restarts());
  return 0;
}

}  // namespace hexapod::run
