#pragma once
// DDS-Security for Fast DDS 2.9 as plain data: where an identity's files are (the layout of
// tools/hexapod-pki), the <propertiesPolicy> XML that turns the builtin plugins on for a
// participant, and a start-up check of those files that names the file at fault. No DDS here:
// the site's profile generator and the services include the XML in their participant profiles.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hexapod::security {

/// A file is missing, unreadable or wrong; what() names the file and the reason.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Absolute paths of one identity's files.
struct IdentityFiles {
  std::string identity_ca;     ///< CA that signed every participant's certificate
  std::string certificate;     ///< this identity's certificate (PEM)
  std::string private_key;     ///< its key (PEM, mode 0600)
  std::string crl;             ///< the identity CA's revocation list; empty: none
  std::string permissions_ca;  ///< CA that signed governance and permissions
  std::string governance;      ///< signed governance (S/MIME)
  std::string permissions;     ///< signed permissions (S/MIME), one grant per identity
};

/// The files of `name` in a directory made by `tools/hexapod-pki` (DIR/identity_ca.pem,
/// DIR/identities/NAME/cert.pem, ...). `dir` is made absolute; the CRL is included only when
/// DIR/identity_crl.pem exists. Throws SecurityError for an empty name or one that is not a
/// plain identifier (it becomes a path).
IdentityFiles identityFiles(const std::string& dir, const std::string& name);

/// "file:///abs/path" (Fast DDS 2.9 refuses "file:/abs" and relative paths). Throws
/// SecurityError for a relative or empty path.
std::string fileUri(const std::string& path);

/// The participant properties (name, value) enabling PKI-DH authentication, Access-Permissions
/// and AES-GCM-GMAC with these files, in the order Fast DDS documents them (what
/// propertiesPolicyXml writes and dds::Node adds to a participant's QoS).
std::vector<std::pair<std::string, std::string>> participantProperties(const IdentityFiles& files);

/// The <propertiesPolicy> element (indented for a participant's <rtps>) enabling PKI-DH
/// authentication, Access-Permissions and AES-GCM-GMAC with these files. XML-escaped.
std::string propertiesPolicyXml(const IdentityFiles& files);

/// `profiles_xml` (a Fast DDS profiles document) with propertiesPolicyXml(files) inserted at the
/// end of the <rtps> of participant `profile_name`. Throws SecurityError when that profile is
/// absent, has no <rtps>, or already has a <propertiesPolicy>.
std::string withSecurity(const std::string& profiles_xml, const std::string& profile_name,
                         const IdentityFiles& files);

/// Checks what Fast DDS would refuse without saying why, in its order: every file readable, the
/// key not readable by others and matching the certificate, the certificate signed by
/// identity_ca, within its validity at `now_s` (Unix seconds) and not in the CRL, governance and
/// permissions signed by permissions_ca, and a grant for this certificate's subject in the
/// permissions, valid at `now_s`. Throws SecurityError naming the first file at fault.
void checkIdentity(const IdentityFiles& files, std::int64_t now_s);
/// checkIdentity at the current time.
void checkIdentity(const IdentityFiles& files);

/// The certificate's subject in RFC 2253 form (what a grant's subject_name must say).
std::string certificateSubject(const std::string& certificate_file);

}  // namespace hexapod::security
