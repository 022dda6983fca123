// The site description (deploy/site/*.pbtxt) and the Fast DDS profiles derived from it: the
// bundled sites load; broken ones name the field; the generated XML parses with Fast DDS's own
// XML parser and says what the site says (clients of both servers, servers that exchange,
// only the host's address, shared memory within the host, the endpoint profiles copied).
#include "hexapod/config/site_config.hpp"
#include "hexapod/config/site_profiles.hpp"
#include "hexapod/config/text_proto.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace hexapod;
using namespace hexapod::site;
namespace xml = eprosima::fastrtps::xmlparser;

namespace {

const std::string kRoot = HEXAPOD_SOURCE_DIR;

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string siteError(const std::string& text) {
  try {
    parseSite(text, "site.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kTwo = R"(
hosts { name: "t" role: "tracker" address: "10.1.0.1" interface: "eth0"
        services: ["hexapod_sim", "controller"] }
hosts { name: "d" role: "dome" address: "10.1.0.2" interface: "eth1"
        services: ["trajectory_planner", "recorder"] discovery_port: 12000 }
recordings_dir: "rec"
)";

std::vector<std::string> oneHostSources() {
  return {readFile(kRoot + "/deploy/qos/single_host.xml"),
          readFile(kRoot + "/deploy/qos/recorder.xml")};
}

}  // namespace

TEST_CASE("the bundled sites load", "[config][site]") {
  const auto s = loadSite(kRoot + "/deploy/site/example.pbtxt");
  REQUIRE(s.hosts.size() == 2);
  CHECK(s.host("tracker").address == "10.88.0.1");
  CHECK(s.host("dome").role == "dome");
  CHECK(s.host("dome").server_id == 1);
  CHECK(s.host("tracker").services.size() == 5);
  CHECK(s.clock_offset_warn_s == Approx(0.005));
  CHECK_THROWS_WITH(s.host("nowhere"), Catch::Contains("hosts: tracker, dome"));
  const auto one = loadSite(kRoot + "/deploy/site/one_host.pbtxt");
  REQUIRE(one.hosts.size() == 1);
  CHECK(one.hosts[0].address == "127.0.0.1");
  CHECK(one.hosts[0].services.size() == 8);  // the loop, planner, recorder and the console
  CHECK(one.hosts[0].services.back() == "hexapod-console");
}

TEST_CASE("a broken site names the field", "[config][site]") {
  std::string t = kTwo;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string x = t;
    x.replace(x.find(from), from.size(), to);
    return siteError(x);
  };
  CHECK_THAT(with("\"10.1.0.2\"", "\"10.1.0\""), Catch::Contains("site.pbtxt:4:") &&
                                                     Catch::Contains("hosts[1].address") &&
                                                     Catch::Contains("IPv4"));
  CHECK_THAT(with("\"10.1.0.2\"", "\"10.1.0.1\""), Catch::Contains("address of two hosts"));
  CHECK_THAT(with("\"10.1.0.2\"", "\"127.0.0.1\""), Catch::Contains("one-host site only"));
  CHECK_THAT(with("role: \"dome\"", "role: \"dom\""),
             Catch::Contains("hosts[1].role") && Catch::Contains("\"dom\""));
  CHECK_THAT(with("name: \"d\"", "name: \"t\""), Catch::Contains("names two hosts"));
  CHECK_THAT(with("\"recorder\"", "\"recordr\""),
             Catch::Contains("hosts[1].services[1]") && Catch::Contains("unknown service"));
  CHECK_THAT(with("\"recorder\"", "\"controller\""), Catch::Contains("runs on two hosts"));
  CHECK_THAT(with("\"trajectory_planner\"", "\"encoder_io\""),
             Catch::Contains("loop service") && Catch::Contains("tracker host"));
  CHECK_THAT(with("interface: \"eth1\"", ""), Catch::Contains("hosts[1].interface"));
  CHECK_THAT(with("recordings_dir: \"rec\"", ""), Catch::Contains("recordings_dir: missing"));
  CHECK_THAT(with("discovery_port: 12000", "discovery_port: 70000"),
             Catch::Contains("hosts[1].discovery_port"));
  CHECK_THAT(with("recordings_dir", "clock_offset_warn_s: -1 recordings_dir"),
             Catch::Contains("clock_offset_warn_s: must be > 0"));
  CHECK_THAT(with("recordings_dir", "hosts_typo: 1 recordings_dir"), Catch::Contains("hosts_typo"));
  CHECK_THAT(siteError("name: \"x\""), Catch::Contains("hosts: missing"));
}

TEST_CASE("endpoint profiles are copied, not written twice", "[config][site]") {
  const auto e = endpointProfiles(readFile(kRoot + "/deploy/qos/single_host.xml"));
  REQUIRE(e.size() == 14);
  CHECK(profileName(e.front()) == "loop.writer");
  CHECK(profileName(e.back()) == "telescope.reader");
  CHECK_THROWS(endpointProfiles("<data_writer profile_name=\"x\"><topic/>"));
  CHECK(serverPrefix(1) == "44.53.01.5f.45.50.52.4f.53.49.4d.41");
}

TEST_CASE("the generated profiles parse with Fast DDS and follow the site", "[config][site]") {
  const auto site = parseSite(kTwo, "site.pbtxt");
  const std::string x = siteProfilesXml(site, "d", oneHostSources());
  CHECK(x.find("10.1.0.2") != std::string::npos);
  CHECK_THROWS_AS(siteProfilesXml(site, "x", {}), std::invalid_argument);
  // Every endpoint profile once (health.writer is in both sources).
  for (const char* n : {"\"loop.writer\"", "\"health.writer\"", "\"recorder.reader\""}) {
    const auto a = x.find(n);
    CHECK(a != std::string::npos);
    CHECK(x.find(n, a + 1) == std::string::npos);
  }
  REQUIRE(xml::XMLProfileManager::loadXMLString(x.c_str(), x.size()) == xml::XMLP_ret::XML_OK);

  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  eprosima::fastrtps::ParticipantAttributes client, recorder, server;
  REQUIRE(xml::XMLProfileManager::fillParticipantAttributes("hexapod.participant", client) ==
          xml::XMLP_ret::XML_OK);
  const auto& cd = client.rtps.builtin.discovery_config;
  CHECK(cd.discoveryProtocol == DiscoveryProtocol_t::CLIENT);
  REQUIRE(cd.m_DiscoveryServers.size() == 2);
  // Only this host's address on UDP; shared memory first.
  REQUIRE(client.rtps.userTransports.size() == 2);
  CHECK(std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
            client.rtps.userTransports[0]) != nullptr);
  const auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      client.rtps.userTransports[1]);
  REQUIRE(udp);
  CHECK(udp->interfaceWhiteList == std::vector<std::string>{"10.1.0.2"});

  REQUIRE(xml::XMLProfileManager::fillParticipantAttributes("recorder.participant", recorder) ==
          xml::XMLP_ret::XML_OK);
  CHECK(recorder.rtps.builtin.discovery_config.discoveryProtocol ==
        DiscoveryProtocol_t::SUPER_CLIENT);
  CHECK(recorder.rtps.builtin.discovery_config.m_DiscoveryServers.size() == 2);

  REQUIRE(xml::XMLProfileManager::fillParticipantAttributes("hexapod.server", server) ==
          xml::XMLP_ret::XML_OK);
  const auto& sd = server.rtps.builtin.discovery_config;
  CHECK(sd.discoveryProtocol == DiscoveryProtocol_t::SERVER);
  // The other host's server (the tracker's, id 0) as its peer, so the two exchange.
  REQUIRE(sd.m_DiscoveryServers.size() == 1);
  std::ostringstream peer;
  peer << sd.m_DiscoveryServers.front().guidPrefix;
  CHECK(peer.str() == serverPrefix(0));
  std::ostringstream own;
  own << server.rtps.prefix;
  CHECK(own.str() == serverPrefix(1));
  REQUIRE(server.rtps.builtin.metatrafficUnicastLocatorList.size() == 1);
  CHECK(server.rtps.builtin.metatrafficUnicastLocatorList.begin()->port == 12000);
}

TEST_CASE("a secure site names each host's identities and discovers without a server",
          "[config][site]") {
  std::string t = kTwo;
  auto with = [&](const std::string& extra) { return siteError(t + extra); };
  CHECK_THAT(with("security { mode: \"secure\" }"),
             Catch::Contains("hosts[0].pki_dir: missing") && Catch::Contains("hexapod-pki"));
  CHECK_THAT(with("security { mode: \"safe\" pki_dir: \"/p\" }"),
             Catch::Contains("security.mode") && Catch::Contains("\"safe\""));
  CHECK(!parseSite(t, "site.pbtxt").secure);  // no security: plain (hexapod-run warns)
  t.replace(t.find("discovery_port: 12000"), 21, "discovery_port: 12000 pki_dir: \"/dome/pki\"");
  const auto site = parseSite(t + "security { pki_dir: \"/etc/hexapod/pki\" }", "site.pbtxt");
  CHECK(site.secure);  // mode defaults to secure once the block is there
  CHECK(site.host("t").pki_dir == "/etc/hexapod/pki");
  CHECK(site.host("d").pki_dir == "/dome/pki");

  // DDS-Security derives the GUID prefix from the certificate: no server prefix to name, so
  // simple discovery, unicast to both hosts.
  const std::string x = siteProfilesXml(site, "d", oneHostSources());
  REQUIRE(xml::XMLProfileManager::loadXMLString(x.c_str(), x.size()) == xml::XMLP_ret::XML_OK);
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  for (const char* name : {"hexapod.participant", "recorder.participant"}) {
    INFO(name);
    eprosima::fastrtps::ParticipantAttributes p;
    REQUIRE(xml::XMLProfileManager::fillParticipantAttributes(name, p) == xml::XMLP_ret::XML_OK);
    CHECK(p.rtps.builtin.discovery_config.discoveryProtocol == DiscoveryProtocol_t::SIMPLE);
    CHECK(p.rtps.builtin.discovery_config.m_DiscoveryServers.empty());
    CHECK(p.rtps.builtin.initialPeersList.size() == 2);
    // UDP only: no shared memory under DDS-Security (site_profiles.cpp says why).
    for (const auto& t : p.rtps.userTransports)
      CHECK(std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) ==
            nullptr);
    CHECK(!p.rtps.userTransports.empty());
  }
}
