// [uplink] (config/uplink_config.h): off by default, its keys required only when enabled, ids
// and the pseudonym key checked, and read both by the service's loader and on its own.
#include "config/uplink_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config/daemon_config.h"
#include "config_files.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;
using test::ConfigTestDir;
using test::FailsWith;
using test::kMinimalConfig;
using test::WriteConfig;
using test::WriteFile;

// An enabled [uplink] with every required key, starting on line 5 (after kMinimalConfig).
std::string EnabledUplink(const fs::path& dir) {
  WriteFile(dir, "site.key", "0123456789abcdef-site-secret");
  return "[uplink]\n"                            // 5
         "enabled = true\n"                      // 6
         "broker_host = \"hub.clinic.lan\"\n"    // 7
         "ca_file = \"tls/ca.pem\"\n"            // 8
         "cert_file = \"tls/unit.pem\"\n"        // 9
         "key_file = \"tls/unit.key\"\n"         // 10
         "site_id = \"clinic-7\"\n"              // 11
         "unit_id = \"unit-3\"\n"                // 12
         "pseudonym_key_file = \"site.key\"\n";  // 13
}

TEST(UplinkConfig, IsOffByDefault) {
  const fs::path dir = ConfigTestDir();
  auto config = LoadDaemonConfig(WriteConfig(dir, kMinimalConfig));
  ASSERT_TRUE(config) << config.error().Message();
  EXPECT_FALSE(config->uplink.enabled);
  EXPECT_EQ(config->uplink.broker_port, 8883);
  EXPECT_EQ(config->uplink.outbox_max_rows, 50000);
  EXPECT_EQ(config->uplink.receipt_wait_s, 30);
  // The shipped embedded default keeps its results at home too.
  auto shipped = LoadUplinkConfig(test::ConfigDir() + "/vtherapist.toml");
  ASSERT_TRUE(shipped) << shipped.error().Message();
  EXPECT_FALSE(shipped->enabled);
}

TEST(UplinkConfig, ReadsAnEnabledTableWithPathsAgainstTheFile) {
  const fs::path dir = ConfigTestDir();
  const std::string path = WriteConfig(dir, std::string(kMinimalConfig) + EnabledUplink(dir) +
                                                "broker_port = 18883\noutbox_max_rows = 500\n"
                                                "receipt_wait_s = 5\n");
  auto config = LoadDaemonConfig(path);
  ASSERT_TRUE(config) << config.error().Message();
  const UplinkConfig& u = config->uplink;
  EXPECT_TRUE(u.enabled);
  EXPECT_EQ(u.broker_host, "hub.clinic.lan");
  EXPECT_EQ(u.broker_port, 18883);
  EXPECT_EQ(u.receipt_wait_s, 5);
  EXPECT_EQ(u.ca_file, (dir / "tls/ca.pem").lexically_normal().string());
  EXPECT_EQ(u.site_id, "clinic-7");
  EXPECT_EQ(u.unit_id, "unit-3");
  EXPECT_EQ(u.pseudonym_key, "0123456789abcdef-site-secret");
  EXPECT_EQ(u.outbox_max_rows, 500);
  // The uplink's own loader reads the same table, and only it.
  auto alone = LoadUplinkConfig(path);
  ASSERT_TRUE(alone) << alone.error().Message();
  EXPECT_EQ(alone->unit_id, "unit-3");
  EXPECT_EQ(alone->broker_port, 18883);
}

TEST(UplinkConfig, EnabledNeedsEveryKeyNamedInTheError) {
  const fs::path dir = ConfigTestDir();
  const std::string path =
      WriteConfig(dir, std::string(kMinimalConfig) + "[uplink]\nenabled = true\n");
  std::vector<Error> errors;
  auto config = LoadUplinkConfig(path, &errors);
  EXPECT_TRUE(
      FailsWith(config, path, 5, "uplink.broker_host: required when uplink.enabled is true"));
  EXPECT_EQ(errors.size(), 7u);
}

TEST(UplinkConfig, RefusesIdsThatCannotBeATopicLevel) {
  const fs::path dir = ConfigTestDir();
  std::string text = std::string(kMinimalConfig) + EnabledUplink(dir);
  text.replace(text.find("\"unit-3\""), 8, "\"unit/3\"");
  const std::string path = WriteConfig(dir, text);
  EXPECT_TRUE(FailsWith(LoadUplinkConfig(path), path, 12,
                        "uplink.unit_id: \"unit/3\" may hold only letters, digits and '-'"));
}

TEST(UplinkConfig, RefusesAShortPseudonymKey) {
  const fs::path dir = ConfigTestDir();
  const std::string text = std::string(kMinimalConfig) + EnabledUplink(dir);
  const std::string path = WriteConfig(dir, text);
  WriteFile(dir, "site.key", "short");
  EXPECT_TRUE(FailsWith(LoadDaemonConfig(path), path, 13,
                        "uplink.pseudonym_key_file: \"" + (dir / "site.key").string() +
                            "\" holds 5 bytes, not 16..4096"));
}

TEST(UplinkConfig, AnUnknownKeyIsAnError) {
  const fs::path dir = ConfigTestDir();
  const std::string path =
      WriteConfig(dir, std::string(kMinimalConfig) + "[uplink]\nbroker = \"mqtts://x\"\n");
  EXPECT_TRUE(FailsWith(LoadUplinkConfig(path), path, 6, "uplink.broker: unknown key"));
}

}  // namespace
}  // namespace vt::config
