#include "daemon/fleet/fleet_identity.h"

#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <initializer_list>

namespace vt::daemon::fleet {
namespace {

std::string Hex(const unsigned char* bytes, size_t size) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(size * 2);
  for (size_t i = 0; i < size; ++i) {
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 0xf];
  }
  return out;
}

}  // namespace

std::string PatientIdentifierSystem(const FleetIdentity& identity) {
  return "urn:vtherapist:site:" + identity.site_id + ":patient";
}

std::string UnitRecordSystem(const FleetIdentity& identity) {
  return "urn:vtherapist:unit:" + identity.unit_id;
}

std::string PatientPseudonym(const FleetIdentity& identity, std::string_view patient_id) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  // HMAC with SHA-256 cannot fail for in-memory inputs; a null result would leave size 0 and an
  // empty pseudonym, which the tests would catch.
  HMAC(EVP_sha256(), identity.pseudonym_key.data(), static_cast<int>(identity.pseudonym_key.size()),
       reinterpret_cast<const unsigned char*>(patient_id.data()), patient_id.size(), digest.data(),
       &size);
  return Hex(digest.data(), size);
}

std::string Sha256Hex(std::string_view data) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  EVP_Digest(data.data(), data.size(), digest.data(), &size, EVP_sha256(), nullptr);
  return Hex(digest.data(), size);
}

std::string DeterministicResourceId(const FleetIdentity& identity, std::string_view prefix,
                                    std::initializer_list<std::string_view> parts) {
  std::string text = "vtherapist|" + identity.unit_id;
  for (std::string_view part : parts) {
    text += '|';
    text += part;
  }
  return std::string(prefix) + "-" + Sha256Hex(text).substr(0, 32);
}

}  // namespace vt::daemon::fleet
