// The common name (CN) of a PEM certificate: the identity the broker takes as the client's user
// name (config/mosquitto/vtherapist.conf, use_identity_as_username), which the uplink checks
// against its unit id before it publishes anything.
#pragma once

#include <string>

#include "base/result.h"

namespace vt::daemon::uplink {

// The subject's CN of the first certificate in `pem_file`. Errors name the file: it cannot be
// read, holds no PEM certificate, or the certificate has no CN.
Result<std::string> CertificateCommonName(const std::string& pem_file);

}  // namespace vt::daemon::uplink
