#include "daemon/uplink/certificate_name.h"

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <array>
#include <cstdio>
#include <memory>

#include "base/errno_text.h"

namespace vt::daemon::uplink {

Result<std::string> CertificateCommonName(const std::string& pem_file) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(pem_file.c_str(), "r"), std::fclose);
  if (!file) return Error{pem_file, 0, "cannot read the certificate: " + ErrnoText()};
  std::unique_ptr<X509, void (*)(X509*)> certificate(
      PEM_read_X509(file.get(), nullptr, nullptr, nullptr), X509_free);
  if (!certificate) return Error{pem_file, 0, "holds no PEM certificate"};
  std::array<char, 256> name{};
  const int length =
      X509_NAME_get_text_by_NID(X509_get_subject_name(certificate.get()), NID_commonName,
                                name.data(), static_cast<int>(name.size()));
  if (length <= 0) return Error{pem_file, 0, "the certificate's subject has no CN"};
  return std::string(name.data(), static_cast<size_t>(length));
}

}  // namespace vt::daemon::uplink
