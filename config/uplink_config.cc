#include "config/uplink_config.h"

#include <fstream>
#include <iterator>
#include <optional>
#include <string_view>

#include "config/error_log.h"
#include "config/toml_reader.h"

namespace vt::config {
namespace {

constexpr size_t kMaxFleetIdLength = 32;
constexpr size_t kMinKeyBytes = 16;
constexpr size_t kMaxKeyBytes = 4096;

// A site or unit id: it goes into an MQTT topic and a certificate's CN, so only [A-Za-z0-9-].
void ReadFleetId(TableReader& t, std::string_view key, std::string* out) {
  std::string id;
  if (!t.String(key, &id, false, kMaxFleetIdLength)) return;
  for (char c : id) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-';
    if (!ok) {
      t.Fail(key, TableReader::Quote(id) + " may hold only letters, digits and '-'");
      return;
    }
  }
  *out = id;
}

// The secret's bytes, read whole; errors name the key.
void ReadKeyFile(TableReader& t, UplinkConfig* out) {
  std::ifstream in(out->pseudonym_key_file, std::ios::binary);
  if (!in) {
    t.Fail("pseudonym_key_file", TableReader::Quote(out->pseudonym_key_file) + " cannot be read");
    return;
  }
  std::string key((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (key.size() < kMinKeyBytes || key.size() > kMaxKeyBytes) {
    t.Fail("pseudonym_key_file",
           TableReader::Quote(out->pseudonym_key_file) + " holds " + std::to_string(key.size()) +
               " bytes, not " + std::to_string(kMinKeyBytes) + ".." + std::to_string(kMaxKeyBytes));
    return;
  }
  out->pseudonym_key = std::move(key);
}

}  // namespace

void ReadUplinkTable(TableReader& t, UplinkConfig* out) {
  t.Bool("enabled", &out->enabled);
  t.String("broker_host", &out->broker_host, false, 253);
  t.Integer("broker_port", 1, 65535, &out->broker_port);
  t.Path("ca_file", PathKind::kAny, &out->ca_file);
  t.Path("cert_file", PathKind::kAny, &out->cert_file);
  t.Path("key_file", PathKind::kAny, &out->key_file);
  ReadFleetId(t, "site_id", &out->site_id);
  ReadFleetId(t, "unit_id", &out->unit_id);
  const bool has_key_file =
      t.Path("pseudonym_key_file", out->enabled ? PathKind::kExistingFile : PathKind::kAny,
             &out->pseudonym_key_file);
  t.Int64("outbox_max_rows", 100, 10000000, &out->outbox_max_rows);
  t.Integer("keepalive_s", 5, 3600, &out->keepalive_s);
  t.Integer("max_inflight", 1, 1000, &out->max_inflight);
  t.Integer("receipt_wait_s", 1, 3600, &out->receipt_wait_s);
  if (!out->enabled) return;
  for (std::string_view key : {"broker_host", "ca_file", "cert_file", "key_file", "site_id",
                               "unit_id", "pseudonym_key_file"}) {
    if (!t.Has(key)) t.Fail(key, "required when uplink.enabled is true");
  }
  if (has_key_file) ReadKeyFile(t, out);
}

Result<UplinkConfig> LoadUplinkConfig(const std::string& path, std::vector<Error>* all_errors) {
  ErrorLog log;
  UplinkConfig config;
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(config), all_errors);
  }
  TableReader root(document->root, "", *document, &log);
  if (std::optional<TableReader> table = root.Table("uplink")) {
    ReadUplinkTable(*table, &config);
    table->Finish();
  }
  return log.Conclude(std::move(config), all_errors);
}

}  // namespace vt::config
