// Units' client certificates for the fleet's scale benchmark (fleet_scale.cc), made through
// OpenSSL's API in this process: an EC P-256 key and an X.509 certificate with CN = the unit's id,
// signed by the test's CA, as tests/uplink/test_broker.h makes them with the openssl CLI. Two
// openssl processes per unit would take a minute for 1,000 units; this takes about a second.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::bench {

// Writes `dir`/<unit>.pem and `dir`/<unit>.key for each of `units` (a file pair already there
// is kept: the cache), signed by the CA in `ca_pem` and `ca_key`, valid for two days. Errors
// name the file or the OpenSSL call that failed.
Status MakeUnitCertificates(const std::filesystem::path& dir, const std::string& ca_pem,
                            const std::string& ca_key, const std::vector<std::string>& units);

}  // namespace vt::bench
