#include "unit_certificates.h"

#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509.h>

#include <cstdio>
#include <memory>

namespace vt::bench {
namespace {

using Key = std::unique_ptr<EVP_PKEY, void (*)(EVP_PKEY*)>;
using Certificate = std::unique_ptr<X509, void (*)(X509*)>;
using File = std::unique_ptr<FILE, int (*)(FILE*)>;

Error OpenSslError(const std::string& what) {
  char text[256] = "";
  ERR_error_string_n(ERR_get_error(), text, sizeof text);
  return Error{"openssl", 0, what + ": " + text};
}

Result<File> Open(const std::filesystem::path& path, const char* mode) {
  File file(std::fopen(path.c_str(), mode), std::fclose);
  if (!file) return Error{path.string(), 0, "cannot open"};
  return file;
}

// One unit's key and certificate, CN `unit`, issued by `ca` with `ca_key`.
Status MakeOne(const std::filesystem::path& dir, const std::string& unit, X509* ca,
               EVP_PKEY* ca_key) {
  Key key(EVP_EC_gen("P-256"), EVP_PKEY_free);
  if (!key) return OpenSslError("EVP_EC_gen");
  Certificate cert(X509_new(), X509_free);
  if (!cert) return OpenSslError("X509_new");
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof serial) != 1) return OpenSslError("RAND_bytes");
  serial[0] &= 0x7f;  // a positive serial
  BIGNUM* number = BN_bin2bn(serial, sizeof serial, nullptr);
  const bool serial_set =
      number != nullptr && BN_to_ASN1_INTEGER(number, X509_get_serialNumber(cert.get())) != nullptr;
  BN_free(number);
  if (!serial_set) return OpenSslError("the serial number");
  X509_NAME* name = X509_get_subject_name(cert.get());
  if (X509_set_version(cert.get(), 2) != 1 ||
      X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                                 reinterpret_cast<const unsigned char*>(unit.c_str()), -1, -1,
                                 0) != 1 ||
      X509_set_issuer_name(cert.get(), X509_get_subject_name(ca)) != 1 ||
      X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600) == nullptr ||
      X509_gmtime_adj(X509_getm_notAfter(cert.get()), 2 * 86400) == nullptr ||
      X509_set_pubkey(cert.get(), key.get()) != 1 ||
      X509_sign(cert.get(), ca_key, EVP_sha256()) == 0) {
    return OpenSslError("the certificate of " + unit);
  }
  auto key_file = Open(dir / (unit + ".key"), "w");
  if (!key_file) return key_file.error();
  if (PEM_write_PrivateKey(key_file->get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) !=
      1) {
    return OpenSslError("writing the key of " + unit);
  }
  auto cert_file = Open(dir / (unit + ".pem"), "w");
  if (!cert_file) return cert_file.error();
  if (PEM_write_X509(cert_file->get(), cert.get()) != 1) {
    return OpenSslError("writing the certificate of " + unit);
  }
  return {};
}

}  // namespace

Status MakeUnitCertificates(const std::filesystem::path& dir, const std::string& ca_pem,
                            const std::string& ca_key, const std::vector<std::string>& units) {
  auto ca_file = Open(ca_pem, "r");
  if (!ca_file) return ca_file.error();
  Certificate ca(PEM_read_X509(ca_file->get(), nullptr, nullptr, nullptr), X509_free);
  if (!ca) return OpenSslError("reading " + ca_pem);
  auto key_file = Open(ca_key, "r");
  if (!key_file) return key_file.error();
  Key key(PEM_read_PrivateKey(key_file->get(), nullptr, nullptr, nullptr), EVP_PKEY_free);
  if (!key) return OpenSslError("reading " + ca_key);
  for (const std::string& unit : units) {
    if (std::filesystem::exists(dir / (unit + ".pem")) &&
        std::filesystem::exists(dir / (unit + ".key"))) {
      continue;
    }
    if (auto made = MakeOne(dir, unit, ca.get(), key.get()); !made) return made;
  }
  return {};
}

}  // namespace vt::bench
