#pragma once
// The Fast DDS XML profiles of one host, derived from the site (plain text, no DDS):
//   hexapod.participant (and .shm, the same)  discovery-server CLIENT of every host's server
//   recorder.participant                      SUPER_CLIENT (it creates readers for whatever it
//                                             discovers, so it must hear of every writer)
//   hexapod.server                            this host's discovery server, the others' servers
//                                             listed so that the servers exchange what they know
// Transports: shared memory (site.shared_memory; never on a secure site) within the host, UDPv4 on
// the host's address only (interfaceWhiteList). The endpoint profiles (loop.writer, health.reader,
// recorder.reader...) are copied from the one-host files (deploy/qos/single_host.xml,
// recorder.xml), never written twice.
#include "hexapod/config/site_config.hpp"

#include <string>
#include <vector>

namespace hexapod::site {

/// The `<data_writer>` / `<data_reader>` elements of a Fast DDS profiles file, verbatim, in
/// file order. Throws std::runtime_error when an element is not closed.
std::vector<std::string> endpointProfiles(const std::string& xml);
/// The profile_name of such an element ("" if none).
std::string profileName(const std::string& element);

/// The GUID prefix `fastdds discovery -i id` gives its server.
std::string serverPrefix(std::uint32_t id);

/// The profiles file of host `host` of `site`; `endpoint_sources`: profiles files' text whose
/// endpoint elements are copied (the first of a name wins). Throws std::invalid_argument for
/// an unknown host.
std::string siteProfilesXml(const SiteDescription& site, const std::string& host,
                            const std::vector<std::string>& endpoint_sources);

}  // namespace hexapod::site
