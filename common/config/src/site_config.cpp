#include "hexapod/config/site_config.hpp"

#include "hexapod/config/site.pb.h"
#include "hexapod/config/text_proto.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace hexapod::site {

namespace {

bool isLoopService(const std::string& s) {
  return s == "encoder_io" || s == "state_estimator" || s == "controller" || s == "actuator_io" ||
         s == "hexapod_sim";
}

bool validName(const std::string& n) {
  return !n.empty() && n.size() <= 32 && std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

SiteDescription fromMessage(const config::Site& m, const TextProtoLocations& where) {
  SiteDescription s;
  s.file = where.path();
  s.name = m.name();
  s.recordings_dir = m.recordings_dir();
  if (m.has_clock_offset_warn_s()) {
    where.check(std::isfinite(m.clock_offset_warn_s()) && m.clock_offset_warn_s() > 0,
                "clock_offset_warn_s", "must be > 0 (s)");
    s.clock_offset_warn_s = m.clock_offset_warn_s();
  }
  if (m.has_shared_memory()) s.shared_memory = m.shared_memory();
  where.check(m.domain_id() <= 232, "domain_id", "must be 0..232");
  s.domain_id = static_cast<int>(m.domain_id());
  where.check(m.hosts_size() > 0, "hosts", "missing (at least one host)");
  const std::string mode = !m.has_security()             ? "plain"
                           : m.security().mode().empty() ? "secure"
                                                         : m.security().mode();
  where.check(mode == "secure" || mode == "plain", "security.mode",
              "must be \"secure\" or \"plain\", got \"" + mode + "\"");
  s.secure = mode == "secure";
  const std::filesystem::path base = std::filesystem::absolute(where.path()).parent_path();
  auto resolved = [&](const std::string& dir) {
    if (dir.empty()) return dir;
    const std::filesystem::path p(dir);
    return (p.is_absolute() ? p : base / p).lexically_normal().string();
  };
  std::set<std::string> names, addresses, placed;
  std::set<std::uint32_t> ids;
  bool recorder = false;
  for (int i = 0; i < m.hosts_size(); ++i) {
    const auto& h = m.hosts(i);
    const std::string at = "hosts[" + std::to_string(i) + "]";
    where.check(validName(h.name()), at + ".name",
                "must be 1-32 characters of a-z, 0-9, _ and -, got \"" + h.name() + "\"");
    where.check(names.insert(h.name()).second, at + ".name",
                "\"" + h.name() + "\" names two hosts");
    where.check(h.role() == "tracker" || h.role() == "dome", at + ".role",
                "must be \"tracker\" or \"dome\", got \"" + h.role() + "\"");
    in_addr a{};
    where.check(inet_pton(AF_INET, h.address().c_str(), &a) == 1, at + ".address",
                "must be a dotted IPv4 address, got \"" + h.address() + "\"");
    where.check(addresses.insert(h.address()).second, at + ".address",
                h.address() + " is the address of two hosts");
    where.check(h.address().rfind("127.", 0) != 0 || m.hosts_size() == 1, at + ".address",
                "a loopback address is for a one-host site only (the other hosts cannot reach it)");
    where.check(!h.interface().empty(), at + ".interface", "missing (e.g. \"eno1\", \"lo\")");
    where.check(h.discovery_port() <= 65535, at + ".discovery_port", "must be 1..65535");
    SiteHost host;
    host.name = h.name();
    host.role = h.role();
    host.address = h.address();
    host.interface = h.interface();
    if (h.discovery_port() != 0)
      host.discovery_port = static_cast<std::uint16_t>(h.discovery_port());
    host.server_id = h.has_server_id() ? h.server_id() : static_cast<std::uint32_t>(i);
    if (s.secure) {
      host.pki_dir = resolved(!h.pki_dir().empty() ? h.pki_dir() : m.security().pki_dir());
      where.check(!host.pki_dir.empty(), at + ".pki_dir",
                  "missing: a secure site names each host's identity directory (here or in "
                  "security.pki_dir; tools/hexapod-pki layout)");
    }
    where.check(host.server_id <= 255, at + ".server_id", "must be 0..255");
    where.check(ids.insert(host.server_id).second, at + ".server_id",
                std::to_string(host.server_id) + " is the discovery server id of two hosts");
    for (int k = 0; k < h.services_size(); ++k) {
      const std::string& svc = h.services(k);
      const std::string sat = at + ".services[" + std::to_string(k) + "]";
      const auto& known = siteServiceNames();
      where.check(std::find(known.begin(), known.end(), svc) != known.end(), sat,
                  "unknown service \"" + svc + "\"");
      where.check(placed.insert(svc).second, sat, svc + " runs on two hosts (or twice)");
      where.check(!isLoopService(svc) || h.role() == "tracker", sat,
                  svc + " is a loop service: it runs on a tracker host");
      host.services.push_back(svc);
      recorder = recorder || svc == "recorder";
    }
    s.hosts.push_back(std::move(host));
  }
  where.check(!recorder || !s.recordings_dir.empty(), "recordings_dir",
              "missing (a host runs the recorder)");
  return s;
}

}  // namespace

const std::vector<std::string>& siteServiceNames() {
  static const std::vector<std::string> names = {
      "hexapod_sim", "actuator_io",        "controller", "state_estimator",
      "encoder_io",  "trajectory_planner", "recorder",   "hexapod-console"};
  return names;
}

const SiteHost& SiteDescription::host(const std::string& n) const {
  std::string known;
  for (const auto& h : hosts) {
    if (h.name == n) return h;
    known += (known.empty() ? "" : ", ") + h.name;
  }
  throw std::invalid_argument("host \"" + n + "\" is not in " + file + " (hosts: " + known + ")");
}

SiteDescription loadSite(const std::string& path) {
  config::Site m;
  const auto where = loadTextProto(path, m);
  return fromMessage(m, where);
}

SiteDescription parseSite(const std::string& text, const std::string& name) {
  config::Site m;
  const auto where = parseTextProto(text, name, m);
  return fromMessage(m, where);
}

}  // namespace hexapod::site
