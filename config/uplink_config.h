// [uplink]: how the unit's results leave it (issue #23). The service reads it to know who the
// unit is (it fills the outbox only when enabled); vtherapist-uplink reads it to reach the broker.
// Off by default: the embedded demo and a unit without a clinic keep their results at home.
//
// Keys (every key optional unless it says "required"; those marked "when enabled" are required
// only with enabled = true):
//   enabled = false
//   broker_host (when enabled; a host name or address, 1..253 bytes), broker_port [1, 65535] = 8883
//   ca_file, cert_file, key_file (when enabled): the CA that signed the broker's certificate,
//     this unit's certificate (its CN is unit_id) and its private key, PEM. Relative paths are
//     resolved against the file; vtherapist-uplink checks that they can be read, the service does
//     not need them.
//   site_id, unit_id (when enabled): 1..32 of [A-Za-z0-9-], the topic's
//     vtherapist/<site_id>/<unit_id>/results
//   pseudonym_key_file (when enabled; must exist, 16..4096 bytes): the site's secret for the
//     patients' pseudonyms (daemon/fleet/fleet_identity.h); the same file at every unit of a site
//   outbox_max_rows [100, 10000000] = 50000: the outbox's bound (the oldest rows are kept)
//   keepalive_s [5, 3600] = 60, max_inflight [1, 1000] = 20 (messages sent but not yet
//     acknowledged)
//   receipt_wait_s [1, 3600] = 30: seconds without any receipt from the hub before the oldest
//     row without one is offered again (daemon/uplink/outbox_publisher.h)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::config {

class TableReader;

struct UplinkConfig {
  bool enabled = false;
  std::string broker_host;
  int broker_port = 8883;
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string site_id;
  std::string unit_id;
  std::string pseudonym_key_file;
  // The bytes of pseudonym_key_file, read when enabled (empty otherwise).
  std::string pseudonym_key;
  int64_t outbox_max_rows = 50000;
  int keepalive_s = 60;
  int max_inflight = 20;
  int receipt_wait_s = 30;
};

// Reads the [uplink] table `t` into `out` (internal to config/: LoadDaemonConfig and
// LoadUplinkConfig call it; TableReader is config/toml_reader.h's).
void ReadUplinkTable(TableReader& t, UplinkConfig* out);

// Reads only [uplink] of the unit's configuration file `path` (the service's file; its other
// tables are the service's to check, and are not read here). No [uplink] table: the defaults
// (disabled). Errors carry the file, the key's line and the dotted key, as LoadDaemonConfig's.
Result<UplinkConfig> LoadUplinkConfig(const std::string& path,
                                      std::vector<Error>* all_errors = nullptr);

}  // namespace vt::config
