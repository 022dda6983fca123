#include "hexapod/config/site_profiles.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

namespace hexapod::site {

std::vector<std::string> endpointProfiles(const std::string& xml) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const auto w = xml.find("<data_writer", pos), r = xml.find("<data_reader", pos);
    const auto start = std::min(w, r);
    if (start == std::string::npos) break;
    const std::string close = start == w ? "</data_writer>" : "</data_reader>";
    const auto end = xml.find(close, start);
    if (end == std::string::npos)
      throw std::runtime_error("profiles file: an endpoint element is not closed (" + close +
                               " missing)");
    out.push_back(xml.substr(start, end + close.size() - start));
    pos = end + close.size();
  }
  return out;
}

std::string profileName(const std::string& element) {
  const std::string key = "profile_name=\"";
  const auto a = element.find(key);
  if (a == std::string::npos) return "";
  const auto b = element.find('"', a + key.size());
  return b == std::string::npos ? "" : element.substr(a + key.size(), b - a - key.size());
}

std::string serverPrefix(std::uint32_t id) {
  return fmt::format("44.53.{:02x}.5f.45.50.52.4f.53.49.4d.41", id);
}

namespace {

std::string locator(const std::string& address, unsigned port) {
  return fmt::format("<locator><udpv4><address>{}</address><port>{}</port></udpv4></locator>",
                     address, port);
}

std::string remoteServer(const SiteHost& h) {
  return fmt::format(
      "            <RemoteServer prefix=\"{}\">\n"
      "              <metatrafficUnicastLocatorList>{}</metatrafficUnicastLocatorList>\n"
      "            </RemoteServer>\n",
      serverPrefix(h.server_id), locator(h.address, h.discovery_port));
}

// Lease 5 s, announced every second: a 2 s partition drops nobody. Clients ping the servers
// every 250 ms until answered (a server started later is found within that).
constexpr const char* kLease =
    "          <leaseDuration><sec>5</sec></leaseDuration>\n"
    "          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>\n"
    "          <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>\n";

struct Extra {
  std::string rtps, discovery, builtin;  ///< more elements of <rtps>, <discovery_config>, <builtin>
};

std::string participant(const std::string& name, const std::string& kind,
                        const std::vector<std::string>& transports, const std::string& servers,
                        const Extra& extra) {
  std::string t;
  for (const auto& id : transports) t += "<transport_id>" + id + "</transport_id>";
  return fmt::format(
      "  <participant profile_name=\"{}\">\n"
      "    <rtps>\n{}"
      "      <useBuiltinTransports>false</useBuiltinTransports>\n"
      "      <userTransports>{}</userTransports>\n"
      "      <builtin>\n"
      "        <discovery_config>\n"
      "          <discoveryProtocol>{}</discoveryProtocol>\n"
      "{}{}{}"
      "        </discovery_config>\n{}"
      "      </builtin>\n"
      "    </rtps>\n"
      "  </participant>\n",
      name, extra.rtps, t, kind,
      servers.empty()
          ? ""
          : "          <discoveryServersList>\n" + servers + "          </discoveryServersList>\n",
      kLease, extra.discovery, extra.builtin);
}

}  // namespace

std::string siteProfilesXml(const SiteDescription& site, const std::string& host_name,
                            const std::vector<std::string>& endpoint_sources) {
  const SiteHost& host = site.host(host_name);
  std::string all_servers, other_servers;
  for (const auto& h : site.hosts) {
    all_servers += remoteServer(h);
    if (h.name != host.name) other_servers += remoteServer(h);
  }
  const std::string whitelist =
      "      <interfaceWhiteList><address>" + host.address + "</address></interfaceWhiteList>\n";
  std::string x = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- Generated from the site {} for host {} ({}, {} on {}): do not edit, edit the site\n"
      "     file (docs/deployment.md). Endpoint profiles copied from the one-host profiles. -->\n"
      "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
      "  <transport_descriptors>\n"
      "    <transport_descriptor>\n"
      "      <transport_id>shm</transport_id><type>SHM</type>\n"
      "      <segment_size>2097152</segment_size>\n"
      "    </transport_descriptor>\n"
      "    <transport_descriptor>\n"
      "      <transport_id>udp</transport_id><type>UDPv4</type>\n{}"
      "      <maxInitialPeersRange>32</maxInitialPeersRange>\n"
      "    </transport_descriptor>\n"
      // The recorder's socket buffers (deploy/qos/recorder.xml says why: 8 topics at 1 kHz).
      "    <transport_descriptor>\n"
      "      <transport_id>recorder_udp</transport_id><type>UDPv4</type>\n"
      "      "
      "<sendBufferSize>4194304</sendBufferSize><receiveBufferSize>4194304</receiveBufferSize>\n{}"
      "      <maxInitialPeersRange>32</maxInitialPeersRange>\n"
      "    </transport_descriptor>\n"
      "  </transport_descriptors>\n",
      site.file, host.name, host.role, host.address, host.interface, whitelist, whitelist);
  std::vector<std::string> transports;
  // No shared memory on a secure site: with DDS-Security over Fast DDS 2.9's shared-memory
  // transport one run lost every origin-authenticated ActuatorCommand on the tracker (the
  // moves failed with FollowingError), which no run over UDP did (docs/deployment.md, "A
  // secure two-host site, run": few runs, the cause not known).
  if (site.shared_memory && !site.secure) transports.push_back("shm");
  transports.push_back("udp");
  if (site.secure) {
    // DDS-Security derives a participant's GUID prefix from its certificate, so the server's
    // configured prefix (serverPrefix) no longer names it and Fast DDS 2.9's clients never find
    // it: a secure site discovers by the simple protocol, unicast to every host's address
    // (initial peers; no multicast), and runs no discovery server (docs/security.md).
    std::string peers;
    for (const auto& h : site.hosts)
      peers += "<locator><udpv4><address>" + h.address + "</address></udpv4></locator>";
    const Extra simple{"", "", "        <initialPeersList>" + peers + "</initialPeersList>\n"};
    x += participant("hexapod.participant", "SIMPLE", transports, "", simple);
    x += participant("hexapod.participant.shm", "SIMPLE", transports, "", simple);
    x += participant("recorder.participant", "SIMPLE", {"recorder_udp"}, "", simple);
  } else {
    x += participant("hexapod.participant", "CLIENT", transports, all_servers, {});
    x += participant("hexapod.participant.shm", "CLIENT", transports, all_servers, {});
    // UDP only, as deploy/qos/recorder.xml (SHM cost the recorder more CPU on 2 vCPUs).
    x += participant("recorder.participant", "SUPER_CLIENT", {"recorder_udp"}, all_servers, {});
  }
  // The server of this host; the others' servers as its own remote servers: the servers
  // exchange their clients, so a client that has lost one server still hears of everybody.
  x += participant(
      "hexapod.server", "SERVER", {"udp"}, other_servers,
      {"      <prefix>" + serverPrefix(host.server_id) + "</prefix>\n", "",
       "        <metatrafficUnicastLocatorList>" + locator(host.address, host.discovery_port) +
           "</metatrafficUnicastLocatorList>\n"});
  std::set<std::string> seen;
  for (const auto& src : endpoint_sources)
    for (const auto& e : endpointProfiles(src))
      if (seen.insert(profileName(e)).second) x += "  " + e + "\n";
  x += "</profiles>\n";
  return x;
}

}  // namespace hexapod::site
