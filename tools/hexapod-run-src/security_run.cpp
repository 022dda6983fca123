#include "security_run.hpp"

#include "hexapod/dds/launcher.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

namespace hexapod::run {

namespace {
constexpr const char* kPlain =
    "PLAIN DDS: no authentication, no access control: any process on this network can read "
    "and move the hexapod (development only; --secure runs it with DDS-Security)";
}

RunSecurity prepareSecurity(const Options& o) {
  RunSecurity sec;
  if (!o.secure) {
    fmt::print(stderr, "hexapod-run: WARNING: {}\n", kPlain);
    spdlog::warn("{}", kPlain);
    return sec;
  }
  sec.dir = (std::filesystem::path(o.log_dir) / "pki").string();
  sec.throwaway = true;
  const auto t0 = std::chrono::steady_clock::now();
  dds::makeThrowawayPki(sec.dir, dds::pkiIdentities());
  spdlog::info("DDS-Security: throw-away identities in {} ({:.1f} s, tools/hexapod-pki)", sec.dir,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return sec;
}

dds::NodeOptions monitorNode(const Options& o, const std::string& profile, const RunSecurity& sec) {
  dds::NodeOptions n{o.domain, profile, "hexapod.participant", "hexapod-run", 15};
  if (!sec.dir.empty()) n.security = security::identityFiles(sec.dir, "operator");
  return n;
}

std::string hexapodctlSecurityArgs(const RunSecurity& sec) {
  return sec.dir.empty() ? std::string() : "--security '" + sec.dir + "' --identity tcs ";
}

std::string securityLine(const RunSecurity& sec) {
  if (sec.dir.empty())
    return "  security:            PLAIN DDS (no authentication, no access control)";
  return fmt::format("  security:            DDS-Security ({} identities in {})",
                     sec.throwaway ? "throw-away" : "the site's", sec.dir);
}

}  // namespace hexapod::run
