// The Fast DDS side of an identity: file layout, file:// URIs and the <propertiesPolicy> XML.
#include "hexapod/security/security.hpp"

#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

namespace hexapod::security {
namespace {

std::string xmlEscape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool plainName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

IdentityFiles identityFiles(const std::string& dir, const std::string& name) {
  if (dir.empty()) throw SecurityError("identity directory: empty path");
  if (!plainName(name))
    throw SecurityError("identity name '" + name +
                        "': not a plain name (lower-case letters, digits, '_')");
  const std::filesystem::path d = std::filesystem::absolute(dir).lexically_normal();
  const std::filesystem::path id = d / "identities" / name;
  IdentityFiles f;
  f.identity_ca = (d / "identity_ca.pem").string();
  f.certificate = (id / "cert.pem").string();
  f.private_key = (id / "key.pem").string();
  if (std::filesystem::exists(d / "identity_crl.pem")) f.crl = (d / "identity_crl.pem").string();
  f.permissions_ca = (d / "permissions_ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.permissions = (d / "permissions.p7s").string();
  return f;
}

std::string fileUri(const std::string& path) {
  if (path.empty() || path.front() != '/')
    throw SecurityError("'" + path + "': not an absolute path (Fast DDS needs file:///abs/path)");
  return "file://" + path;
}

std::vector<std::pair<std::string, std::string>> participantProperties(const IdentityFiles& f) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  std::vector<std::pair<std::string, std::string>> props = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", fileUri(f.identity_ca)},
      {auth + "identity_certificate", fileUri(f.certificate)},
      {auth + "private_key", fileUri(f.private_key)},
  };
  if (!f.crl.empty()) props.emplace_back(auth + "identity_crl", fileUri(f.crl));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back(access + "permissions_ca", fileUri(f.permissions_ca));
  props.emplace_back(access + "governance", fileUri(f.governance));
  props.emplace_back(access + "permissions", fileUri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return props;
}

std::string propertiesPolicyXml(const IdentityFiles& f) {
  const auto props = participantProperties(f);
  std::string xml = "      <propertiesPolicy>\n        <properties>\n";
  for (const auto& [name, value] : props)
    xml += "          <property><name>" + xmlEscape(name) + "</name><value>" + xmlEscape(value) +
           "</value></property>\n";
  xml += "        </properties>\n      </propertiesPolicy>\n";
  return xml;
}

std::string withSecurity(const std::string& profiles_xml, const std::string& profile_name,
                         const IdentityFiles& files) {
  const std::string key = "profile_name=\"" + profile_name + "\"";
  std::size_t start = profiles_xml.find(key);
  // The attribute must belong to a <participant> element, not a writer or reader profile.
  while (start != std::string::npos) {
    const std::size_t open = profiles_xml.rfind('<', start);
    if (open != std::string::npos && profiles_xml.compare(open, 12, "<participant") == 0) break;
    start = profiles_xml.find(key, start + key.size());
  }
  if (start == std::string::npos)
    throw SecurityError("participant profile '" + profile_name + "' not in the profiles XML");
  const std::size_t end = profiles_xml.find("</participant>", start);
  const std::size_t rtps_end = profiles_xml.find("</rtps>", start);
  if (end == std::string::npos || rtps_end == std::string::npos || rtps_end > end)
    throw SecurityError("participant profile '" + profile_name + "' has no <rtps> element");
  if (profiles_xml.substr(start, end - start).find("<propertiesPolicy>") != std::string::npos)
    throw SecurityError("participant profile '" + profile_name +
                        "' already has a <propertiesPolicy>");
  // Before the indentation of </rtps> when it starts its line, else right before it.
  std::size_t line_start = profiles_xml.rfind('\n', rtps_end);
  line_start = line_start == std::string::npos ? 0 : line_start + 1;
  if (profiles_xml.find_first_not_of(" \t", line_start) != rtps_end) line_start = rtps_end;
  std::string out = profiles_xml;
  out.insert(line_start, propertiesPolicyXml(files));
  return out;
}

}  // namespace hexapod::security
