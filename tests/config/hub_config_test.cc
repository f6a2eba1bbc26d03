// config/hub.toml and its reader (config/hub_config.h): the shipped file loads, paths resolve
// against the file, and a bad, missing or unknown key is an error naming the file, line and key.
#include "config/hub_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config_files.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;
using test::ConfigTestDir;
using test::FailsWith;
using test::WriteFile;

constexpr char kHub[] =
    "[broker]\n"                                  // 1
    "host = \"broker.clinic.lan\"\n"              // 2
    "ca_file = \"tls/ca.pem\"\n"                  // 3
    "cert_file = \"tls/hub.pem\"\n"               // 4
    "key_file = \"tls/hub.key\"\n"                // 5
    "[database]\n"                                // 6
    "conninfo = \"postgresql:///vtherapist\"\n";  // 7

TEST(HubConfig, LoadsTheShippedFile) {
  auto config = LoadHubConfig(test::ConfigDir() + "/hub.toml");
  ASSERT_TRUE(config) << config.error().Message();
  EXPECT_EQ(config->broker_port, 8883);
  EXPECT_EQ(config->client_id, "vtherapist-hub-1");
  EXPECT_EQ(config->share_group, "vtherapist-hubs");
  EXPECT_EQ(config->cert_file, "/etc/vtherapist/hub/hub.pem");
  EXPECT_EQ(config->max_message_bytes, 262144);
  EXPECT_EQ(config->database_conninfo, "postgresql:///vtherapist?host=/run/postgresql");
  EXPECT_EQ(config->fhir_schema, test::ConfigDir() + "/fhir/fhir.schema.json");
  EXPECT_TRUE(fs::is_regular_file(config->fhir_schema));
}

TEST(HubConfig, ResolvesPathsAgainstTheFileAndTakesTheDefaults) {
  const fs::path dir = ConfigTestDir();
  auto config = LoadHubConfig(WriteFile(dir, "hub.toml", kHub));
  ASSERT_TRUE(config) << config.error().Message();
  EXPECT_EQ(config->broker_host, "broker.clinic.lan");
  EXPECT_EQ(config->ca_file, (dir / "tls/ca.pem").lexically_normal().string());
  EXPECT_EQ(config->client_id, "vtherapist-hub");
  EXPECT_EQ(config->session_expiry_s, 2592000);
  EXPECT_EQ(config->keepalive_s, 60);
  EXPECT_EQ(config->fhir_schema, (dir / "fhir/fhir.schema.json").string());
  auto other = LoadHubConfig(
      WriteFile(dir, "schema.toml", std::string(kHub) + "[fhir]\nschema = \"r4/schema.json\"\n"));
  ASSERT_TRUE(other) << other.error().Message();
  EXPECT_EQ(other->fhir_schema, (dir / "r4/schema.json").string());
}

TEST(HubConfig, NamesTheFileLineAndKeyOfEachError) {
  const fs::path dir = ConfigTestDir();
  const std::string path = WriteFile(dir, "hub.toml", std::string(kHub) + "[broker2]\n");
  EXPECT_TRUE(FailsWith(LoadHubConfig(path), path, 8, "broker2: unknown key"));
  const std::string bad_group = WriteFile(
      dir, "group.toml", "[broker]\nshare_group = \"a/b\"\n" + std::string(kHub).substr(9));
  EXPECT_TRUE(FailsWith(LoadHubConfig(bad_group), bad_group, 2,
                        "broker.share_group: \"a/b\" may hold only letters, digits, '-' and '_'"));
  const std::string no_database = WriteFile(
      dir, "nodb.toml", std::string(kHub).substr(0, std::string(kHub).find("[database]")));
  auto missing = LoadHubConfig(no_database);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().reason, "database: required key missing");
  const std::string bad_port = WriteFile(dir, "port.toml", std::string(kHub) + "");
  EXPECT_TRUE(
      FailsWith(LoadHubConfig(WriteFile(dir, "port.toml",
                                        "[broker]\nport = 0\n" + std::string(kHub).substr(9))),
                bad_port, 2, "broker.port: 0 is outside [1, 65535]"));
}

}  // namespace
}  // namespace vt::config
