// Start-up check of an identity's files with OpenSSL (the library Fast DDS's builtin plugins
// use), so each failure Fast DDS reports only as "participant not created" gets its file named.
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "hexapod/security/security.hpp"

namespace hexapod::security {
namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& why) {
  ERR_clear_error();
  throw SecurityError(file + ": " + why);
}

std::string opensslError() {
  const unsigned long e = ERR_peek_last_error();
  if (e == 0) return "";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return std::string(" (") + buf + ")";
}

void requireReadable(const std::string& file, const char* what) {
  if (file.empty()) throw SecurityError(std::string(what) + ": no file given");
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) fail(file, std::string(what) + " missing");
  if (!S_ISREG(st.st_mode)) fail(file, std::string(what) + " is not a regular file");
  if (::access(file.c_str(), R_OK) != 0)
    fail(file, std::string(what) + " unreadable (permissions)");
}

Bio openFile(const std::string& file, const char* what) {
  requireReadable(file, what);
  Bio b(BIO_new_file(file.c_str(), "r"));
  if (!b) fail(file, std::string("cannot open the ") + what + opensslError());
  return b;
}

Cert readCert(const std::string& file, const char* what) {
  Bio b = openFile(file, what);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(file, std::string(what) + " is not a PEM certificate" + opensslError());
  return c;
}

// A passphrase callback that refuses: OpenSSL would otherwise prompt on the terminal.
int noPassphrase(char*, int, int, void*) { return -1; }

std::string timeText(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Store storeWith(const std::string& ca_file, const char* what, std::int64_t now_s) {
  Cert ca = readCert(ca_file, what);
  Store s(X509_STORE_new());
  if (!s || X509_STORE_add_cert(s.get(), ca.get()) != 1)
    fail(ca_file, std::string("cannot use the ") + what + opensslError());
  X509_VERIFY_PARAM* p = X509_STORE_get0_param(s.get());
  X509_VERIFY_PARAM_set_time(p, static_cast<time_t>(now_s));
  // The CAs made by hexapod-pki are plain CAs: no S/MIME or TLS purpose to require.
  X509_STORE_set_purpose(s.get(), X509_PURPOSE_ANY);
  return s;
}

void checkCertificate(const IdentityFiles& f, X509* cert, std::int64_t now_s) {
  Store store = storeWith(f.identity_ca, "identity CA", now_s);
  if (!f.crl.empty()) {
    Bio b = openFile(f.crl, "identity CRL");
    Crl crl(PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
    if (!crl) fail(f.crl, "identity CRL is not a PEM CRL" + opensslError());
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1)
    fail(f.certificate, "cannot verify the certificate" + opensslError());
  if (X509_verify_cert(ctx.get()) == 1) return;
  const int err = X509_STORE_CTX_get_error(ctx.get());
  switch (err) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      fail(f.certificate, "certificate expired on " + timeText(X509_get0_notAfter(cert)));
    case X509_V_ERR_CERT_NOT_YET_VALID:
      fail(f.certificate, "certificate not valid before " + timeText(X509_get0_notBefore(cert)));
    case X509_V_ERR_CERT_REVOKED:
      fail(f.certificate, "certificate revoked (in " + f.crl + ")");
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
    case X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE:
      fail(f.certificate,
           "certificate not signed by the identity CA " + f.identity_ca + " (wrong CA)");
    case X509_V_ERR_CRL_HAS_EXPIRED:
    case X509_V_ERR_CRL_SIGNATURE_FAILURE:
    case X509_V_ERR_UNABLE_TO_GET_CRL:
      fail(f.crl, std::string("identity CRL unusable: ") + X509_verify_cert_error_string(err));
    default:
      fail(f.certificate,
           std::string("certificate refused: ") + X509_verify_cert_error_string(err));
  }
}

// The signed document's content (S/MIME, signed with -text), verified against the CA.
std::string verifiedContent(const std::string& file, const char* what, const std::string& ca_file,
                            std::int64_t now_s) {
  Store store = storeWith(ca_file, "permissions CA", now_s);
  Bio in = openFile(file, what);
  BIO* data_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &data_raw));
  Bio data(data_raw);
  if (!p7) fail(file, std::string(what) + " is not an S/MIME signed document" + opensslError());
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1)
    fail(file, std::string(what) + ": signature does not verify with the permissions CA " +
                   ca_file + " (tampered, or signed by another CA)" + opensslError());
  char* text = nullptr;
  const long n = BIO_get_mem_data(out.get(), &text);
  return std::string(text, static_cast<std::size_t>(n));
}

std::string between(const std::string& s, const std::string& open, const std::string& close,
                    std::size_t from = 0) {
  const std::size_t a = s.find(open, from);
  if (a == std::string::npos) return "";
  const std::size_t b = s.find(close, a + open.size());
  if (b == std::string::npos) return "";
  return s.substr(a + open.size(), b - a - open.size());
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) of a grant's validity; -1 when malformed.
std::int64_t parseGrantTime(const std::string& t) {
  std::tm tm{};
  if (!strptime(t.c_str(), "%Y-%m-%dT%H:%M:%S", &tm)) return -1;
  return static_cast<std::int64_t>(timegm(&tm));
}

void checkGrant(const IdentityFiles& f, const std::string& permissions, const std::string& subject,
                std::int64_t now_s) {
  std::vector<std::string> subjects;
  for (std::size_t at = permissions.find("<grant"); at != std::string::npos;
       at = permissions.find("<grant", at + 6)) {
    const std::size_t end = permissions.find("</grant>", at);
    const std::string grant = permissions.substr(at, end == std::string::npos ? end : end - at);
    const std::string s = between(grant, "<subject_name>", "</subject_name>");
    if (s != subject) {
      subjects.push_back(s);
      continue;
    }
    const std::int64_t nb = parseGrantTime(between(grant, "<not_before>", "</not_before>"));
    const std::int64_t na = parseGrantTime(between(grant, "<not_after>", "</not_after>"));
    if (nb < 0 || na < 0) fail(f.permissions, "grant for " + subject + ": malformed validity");
    if (now_s < nb || now_s > na)
      fail(f.permissions, "grant for " + subject + " outside its validity (" +
                              between(grant, "<not_before>", "</not_before>") + " to " +
                              between(grant, "<not_after>", "</not_after>") + ")");
    return;
  }
  std::string list;
  for (const auto& s : subjects) list += (list.empty() ? "" : "; ") + s;
  fail(f.permissions, "no grant for " + subject + " (the permissions are for: " +
                          (list.empty() ? "nobody" : list) + "; revoked, or not re-signed)");
}

}  // namespace

std::string certificateSubject(const std::string& certificate_file) {
  Cert c = readCert(certificate_file, "certificate");
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c.get()), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void checkIdentity(const IdentityFiles& f, std::int64_t now_s) {
  Cert cert = readCert(f.certificate, "certificate");
  {
    Bio b = openFile(f.private_key, "private key");
    struct stat st {};
    ::stat(f.private_key.c_str(), &st);
    if (st.st_mode & S_IROTH)
      fail(f.private_key, "private key readable by every user (chmod 0600)");
    Key key(PEM_read_bio_PrivateKey(b.get(), nullptr, noPassphrase, nullptr));
    if (!key) fail(f.private_key, "not an unencrypted PEM private key" + opensslError());
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      fail(f.private_key, "private key does not belong to " + f.certificate);
  }
  checkCertificate(f, cert.get(), now_s);
  verifiedContent(f.governance, "governance", f.permissions_ca, now_s);
  const std::string permissions =
      verifiedContent(f.permissions, "permissions", f.permissions_ca, now_s);
  checkGrant(f, permissions, certificateSubject(f.certificate), now_s);
}

void checkIdentity(const IdentityFiles& files) {
  checkIdentity(files, static_cast<std::int64_t>(std::time(nullptr)));
}

}  // namespace hexapod::security
