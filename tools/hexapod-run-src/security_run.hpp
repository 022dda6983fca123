#pragma once
// hexapod-run's DDS-Security (docs/security.md): the throw-away identities of --secure, the
// loud line of a plain run, and what the summary says.
#include "options.hpp"

#include "hexapod/dds/node.hpp"

#include <string>

namespace hexapod::run {

struct RunSecurity {
  /// The identity directory every service gets (--security); empty: plain DDS.
  std::string dir;
  /// True when the identities were made for this run (hexapod-pki into <log dir>/pki).
  bool throwaway = false;
};

/// --secure: throw-away identities for every service and role in <log_dir>/pki (mode 0700,
/// keys 0600), made with tools/hexapod-pki, ~3 s. Without it: a warning on stderr and in the log
/// that this run is plain DDS. Throws std::runtime_error when hexapod-pki fails.
RunSecurity prepareSecurity(const Options& o);

/// NodeOptions for hexapod-run's own participant (monitor, live line, the demo's commands):
/// identity `operator` (reads everything, may command) when secure.
dds::NodeOptions monitorNode(const Options& o, const std::string& profile, const RunSecurity& sec);

/// The hexapodctl arguments of the demo's round trip: `--security DIR --identity tcs` (the
/// telescope control system's identity) when secure, else none.
std::string hexapodctlSecurityArgs(const RunSecurity& sec);

/// The summary's line: "security: DDS-Security, throw-away identities in DIR" or "security:
/// PLAIN DDS ...".
std::string securityLine(const RunSecurity& sec);

}  // namespace hexapod::run
