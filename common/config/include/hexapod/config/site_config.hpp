#pragma once
// The site description (deploy/site/*.pbtxt, schema common/config/proto/site.proto): hosts,
// services per host, discovery servers, recordings. Validated on load; errors name file,
// line and field (ConfigError). No DDS here: the profiles are text (site_profiles.hpp).
#include <cstdint>
#include <string>
#include <vector>

namespace hexapod::site {

struct SiteHost {
  std::string name, role, address, interface;
  std::vector<std::string> services;
  std::uint16_t discovery_port = 11811;
  std::uint32_t server_id = 0;
  /// DDS-Security identity directory of this host (absolute; its own or the site's); empty on
  /// a plain site.
  std::string pki_dir;
};

struct SiteDescription {
  std::string file;  ///< where it was loaded from (for messages)
  std::string name;
  std::vector<SiteHost> hosts;
  std::string recordings_dir;
  double clock_offset_warn_s = 0.005;
  bool shared_memory = true;
  int domain_id = 0;
  /// DDS-Security: true when the site says "secure" (every host then has a pki_dir).
  bool secure = false;

  /// The host named `name`; throws std::invalid_argument naming the hosts there are.
  const SiteHost& host(const std::string& name) const;
};

/// The services a site may place (the loop's, the dome's): anything else is an error.
const std::vector<std::string>& siteServiceNames();

/// Loads and validates `path`: at least one host; names unique and [a-z0-9_-]+; role tracker
/// or dome; address a dotted IPv4, unique (one host may use 127.0.0.1 only when it is the
/// only host); interface non-empty; services known, each on one host, the loop services
/// (encoder_io, state_estimator, controller, actuator_io, hexapod_sim) on a tracker host;
/// server ids unique and <= 255; ports 1..65535; recordings_dir non-empty when a host runs
/// the recorder; clock_offset_warn_s > 0; domain_id <= 232; security.mode "secure" or
/// "plain", a secure site gives every host a pki_dir (relative ones resolved against the site
/// file's directory).
SiteDescription loadSite(const std::string& path);
/// The same from text (`name` stands for the file in messages).
SiteDescription parseSite(const std::string& text, const std::string& name);

}  // namespace hexapod::site
