// hexapod::security without DDS: the property XML, and the start-up check refusing each broken
// identity of issue 15 item 5 with a message that names the file.
#include <sys/stat.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hexapod/security/security.hpp"
#include "pki_fixture.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using hexapod::security::checkIdentity;
using hexapod::security::IdentityFiles;
using hexapod::security::identityFiles;
using hexapod::security::SecurityError;

namespace {

std::string readText(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& file, const std::string& text) { std::ofstream(file) << text; }

// A scratch copy of one identity's directory layout, to break one file without touching the
// shared PKI.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) {
    dir = fs::temp_directory_path() / ("hexapod-sec-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::copy(hexapod::security::test::pkiDir() + "/site", dir, fs::copy_options::recursive);
  }
  ~Scratch() { fs::remove_all(dir); }
};

std::string refusal(const IdentityFiles& f) {
  try {
    checkIdentity(f);
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("the property XML names every file as a file:/// URI", "[security]") {
  const IdentityFiles f = identityFiles("/etc/hexapod/pki", "controller");
  CHECK(f.certificate == "/etc/hexapod/pki/identities/controller/cert.pem");
  CHECK(f.private_key == "/etc/hexapod/pki/identities/controller/key.pem");
  CHECK(f.crl.empty());  // no /etc/hexapod/pki/identity_crl.pem here
  const std::string xml = hexapod::security::propertiesPolicyXml(f);
  CHECK_THAT(xml, Contains("<name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value>"));
  CHECK_THAT(xml, Contains("<name>dds.sec.auth.builtin.PKI-DH.private_key</name>"
                           "<value>file:///etc/hexapod/pki/identities/controller/key.pem</value>"));
  CHECK_THAT(xml, Contains("<name>dds.sec.access.builtin.Access-Permissions.permissions</name>"
                           "<value>file:///etc/hexapod/pki/permissions.p7s</value>"));
  CHECK_THAT(xml, Contains("<value>builtin.AES-GCM-GMAC</value>"));
  CHECK(xml.find("identity_crl") == std::string::npos);

  IdentityFiles odd = f;
  odd.certificate = "/a&b/<c>.pem";
  CHECK_THAT(hexapod::security::propertiesPolicyXml(odd),
             Contains("file:///a&amp;b/&lt;c&gt;.pem"));
  odd.certificate = "relative/cert.pem";
  CHECK_THROWS_WITH(hexapod::security::propertiesPolicyXml(odd), Contains("not an absolute path"));
  CHECK_THROWS_WITH(identityFiles("/x", "../etc"), Contains("not a plain name"));
  CHECK_THROWS_WITH(identityFiles("/x", ""), Contains("not a plain name"));
}

TEST_CASE("withSecurity adds the policy to one participant profile only", "[security]") {
  const IdentityFiles f = identityFiles("/pki", "tcs");
  const std::string xml =
      "<profiles>\n  <participant profile_name=\"a\">\n    <rtps>\n      <name>a</name>\n"
      "    </rtps>\n  </participant>\n  <participant profile_name=\"b\"><rtps></rtps>"
      "</participant>\n  <data_writer profile_name=\"c\"/>\n</profiles>\n";
  const std::string a = hexapod::security::withSecurity(xml, "a", f);
  const std::size_t policy = a.find("<propertiesPolicy>");
  REQUIRE(policy != std::string::npos);
  CHECK(policy > a.find("<name>a</name>"));
  CHECK(policy < a.find("</rtps>"));
  CHECK(a.find("<propertiesPolicy>", policy + 1) == std::string::npos);
  CHECK(a.find("    </rtps>\n  </participant>\n  <participant profile_name=\"b\">") !=
        std::string::npos);
  const std::string b = hexapod::security::withSecurity(xml, "b", f);
  CHECK(b.find("<propertiesPolicy>") > b.find("profile_name=\"b\""));
  CHECK_THROWS_WITH(hexapod::security::withSecurity(xml, "c", f), Contains("'c' not in"));
  CHECK_THROWS_WITH(hexapod::security::withSecurity(a, "a", f),
                    Contains("already has a <propertiesPolicy>"));
}

TEST_CASE("checkIdentity accepts a good identity and names the file of a broken one",
          "[security]") {
  const std::string site = hexapod::security::test::pkiDir() + "/site";
  const IdentityFiles good = identityFiles(site, "controller");
  REQUIRE_FALSE(good.crl.empty());
  CHECK(refusal(good) == "accepted");
  CHECK(hexapod::security::certificateSubject(good.certificate) == "CN=controller,O=hexapod");
  // The tool's keys are 0600.
  struct stat st {};
  REQUIRE(::stat(good.private_key.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);

  SECTION("missing or unreadable key") {
    IdentityFiles f = good;
    f.private_key = site + "/identities/controller/nokey.pem";
    CHECK_THAT(refusal(f), Contains(f.private_key + ": private key missing"));
    Scratch s("key");
    f = identityFiles(s.dir.string(), "controller");
    fs::permissions(f.private_key, fs::perms::owner_read | fs::perms::others_read);
    CHECK_THAT(refusal(f), Contains(f.private_key + ": private key readable by every user"));
    writeText(f.private_key, "not a key\n");
    fs::permissions(f.private_key, fs::perms::owner_read);
    CHECK_THAT(refusal(f), Contains(f.private_key + ": not an unencrypted PEM private key"));
    f.private_key = identityFiles(site, "tcs").private_key;  // another identity's key
    CHECK_THAT(refusal(f), Contains("does not belong to " + f.certificate));
  }
  SECTION("wrong CA") {
    IdentityFiles f = good;
    const IdentityFiles foreign =
        identityFiles(hexapod::security::test::pkiDir() + "/foreign", "tcs");
    f.certificate = foreign.certificate;
    f.private_key = foreign.private_key;
    CHECK_THAT(refusal(f), Contains(f.certificate + ": certificate not signed by the identity CA"));
    // The foreign site's own permissions, checked against our permissions CA.
    f = good;
    f.permissions = foreign.permissions;
    CHECK_THAT(refusal(f), Contains(f.permissions + ": permissions: signature does not verify"));
  }
  SECTION("expired certificate") {
    const IdentityFiles f = identityFiles(site, "hexapod_sim");
    CHECK_THAT(refusal(f), Contains(f.certificate + ": certificate expired on Jan  2"));
  }
  SECTION("revoked certificate") {
    const IdentityFiles f = identityFiles(site, "actuator_io");
    CHECK_THAT(refusal(f), Contains(f.certificate + ": certificate revoked"));
  }
  SECTION("tampered permissions") {
    Scratch s("tamper");
    const IdentityFiles f = identityFiles(s.dir.string(), "controller");
    std::string text = readText(f.permissions);
    const std::size_t at = text.find("<default>DENY</default>");
    REQUIRE(at != std::string::npos);
    text.replace(at, 23, "<default>ALLOW</default>");
    writeText(f.permissions, text);
    CHECK_THAT(refusal(f), Contains(f.permissions + ": permissions: signature does not verify"));
    writeText(f.governance, "garbage\n");
    CHECK_THAT(refusal(f),
               Contains(f.governance + ": governance is not an S/MIME signed document"));
  }
  SECTION("permissions for another subject") {
    // state_estimator was issued after the last signing: a valid certificate without a grant.
    const IdentityFiles f = identityFiles(site, "state_estimator");
    CHECK_THAT(refusal(f), Contains(f.permissions + ": no grant for CN=state_estimator,O=hexapod"));
    CHECK_THAT(refusal(f), Contains("CN=controller,O=hexapod"));
  }
  SECTION("a grant outside its validity") {
    CHECK_THAT(refusal(identityFiles(site, "controller")), Contains("accepted"));
    std::string why;
    try {
      checkIdentity(good, std::time(nullptr) + 400LL * 86400);
    } catch (const SecurityError& e) {
      why = e.what();
    }
    // 400 days on, the certificate (365 days) expires first: the first fault is named.
    CHECK_THAT(why, Contains(good.certificate + ": certificate expired"));
  }
}
