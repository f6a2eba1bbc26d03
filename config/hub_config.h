// The hub's configuration (issue #23), config/hub.toml: vtherapist-hub reads it and nothing else
// does. Every key is checked as the unit's file is (config/toml_reader.h): an unknown key, a
// missing required one or a value out of range is an error with the file, line and dotted key.
//
// Keys (required unless a default is given):
//   [broker]
//     host (1..253 bytes), port [1, 65535] = 8883
//     ca_file, cert_file, key_file: the CA that signed the broker's certificate, the hub's
//       certificate (CN "hub", config/mosquitto/acl) and its key, PEM; relative to the file
//     client_id (1..64 of [A-Za-z0-9_-]) = "vtherapist-hub": the persistent session; each hub of
//       a group needs its own, the same across its restarts
//     share_group (1..64 of [A-Za-z0-9_-]) = "vtherapist-hubs": hubs with the same group split
//       the stream
//     keepalive_s [5, 3600] = 60
//     session_expiry_s [60, 4294967295] = 2592000 (30 days, the broker's
//       persistent_client_expiration): how long the broker keeps the hub's queue while it is away
//     max_message_bytes [1024, 268435455] = 262144 (the broker's max_packet_size)
//   [database]
//     conninfo (1..4096 bytes): libpq's connection string, "postgresql://..." or "key=value"
//   [fhir]
//     schema = "fhir/fhir.schema.json": HL7's FHIR R4 JSON schema (config/fhir/README.md) every
//       received resource is checked against; relative to the file
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::config {

struct HubConfig {
  std::string broker_host;
  int broker_port = 8883;
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string client_id = "vtherapist-hub";
  std::string share_group = "vtherapist-hubs";
  int keepalive_s = 60;
  int64_t session_expiry_s = 2592000;
  int64_t max_message_bytes = 262144;
  std::string database_conninfo;
  std::string fhir_schema;  // resolved; the default is beside the file
};

// Reads `path`. Errors carry the file, the key's line and the dotted key ("broker.port: 0 is
// outside [1, 65535]"); `all_errors` (may be null) receives every one.
Result<HubConfig> LoadHubConfig(const std::string& path, std::vector<Error>* all_errors = nullptr);

}  // namespace vt::config
