#include "config/hub_config.h"

#include <optional>
#include <string_view>

#include "config/error_log.h"
#include "config/toml_reader.h"

namespace vt::config {
namespace {

constexpr size_t kMaxNameLength = 64;

// A client id or share group: both go into MQTT (a share group may hold no '/', '+' or '#').
void ReadName(TableReader& t, std::string_view key, std::string* out) {
  std::string name;
  if (!t.String(key, &name, false, kMaxNameLength)) return;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) {
      t.Fail(key, TableReader::Quote(name) + " may hold only letters, digits, '-' and '_'");
      return;
    }
  }
  *out = name;
}

void ReadBroker(TableReader& t, HubConfig* out) {
  for (std::string_view key : {"host", "ca_file", "cert_file", "key_file"}) t.Require(key);
  t.String("host", &out->broker_host, false, 253);
  t.Integer("port", 1, 65535, &out->broker_port);
  t.Path("ca_file", PathKind::kAny, &out->ca_file);
  t.Path("cert_file", PathKind::kAny, &out->cert_file);
  t.Path("key_file", PathKind::kAny, &out->key_file);
  ReadName(t, "client_id", &out->client_id);
  ReadName(t, "share_group", &out->share_group);
  t.Integer("keepalive_s", 5, 3600, &out->keepalive_s);
  t.Int64("session_expiry_s", 60, 4294967295LL, &out->session_expiry_s);
  t.Int64("max_message_bytes", 1024, 268435455, &out->max_message_bytes);
}

}  // namespace

Result<HubConfig> LoadHubConfig(const std::string& path, std::vector<Error>* all_errors) {
  ErrorLog log;
  HubConfig config;
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(config), all_errors);
  }
  config.fhir_schema = (document->dir / "fhir" / "fhir.schema.json").lexically_normal().string();
  TableReader root(document->root, "", *document, &log);
  root.Require("broker");
  root.Require("database");
  if (std::optional<TableReader> broker = root.Table("broker")) {
    ReadBroker(*broker, &config);
    broker->Finish();
  }
  if (std::optional<TableReader> database = root.Table("database")) {
    database->Require("conninfo");
    database->String("conninfo", &config.database_conninfo, false, 4096);
    database->Finish();
  }
  if (std::optional<TableReader> fhir = root.Table("fhir")) {
    fhir->Path("schema", PathKind::kAny, &config.fhir_schema);
    fhir->Finish();
  }
  root.Finish();
  return log.Conclude(std::move(config), all_errors);
}

}  // namespace vt::config
