// scripts/fleet-demo end to end (issue #23's "Must show"): broker, database, three units and
// their uplinks, one hub; its JSON says every unit's repetitions reached PostgreSQL, and when it
// is done nothing it started is left running and its temporary directory is gone.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace vt::test {
namespace {

namespace fs = std::filesystem;

std::string Output(const std::string& command, int* exit_status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  *exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(FleetDemo, EveryUnitsRepetitionsReachPostgresqlAndNothingIsLeftRunning) {
  if (std::system("command -v mosquitto >/dev/null && command -v psql >/dev/null && "
                  "command -v sqlite3 >/dev/null") != 0) {
    GTEST_SKIP() << "mosquitto, psql and sqlite3 are needed (scripts/install-deps)";
  }
  const fs::path tmp = TempDir("fleet_demo");
  // The programs this test suite was built with (build/daemon/vtherapistd -> build).
  const fs::path build = fs::path(DaemonBinary()).parent_path().parent_path();
  int status = -1;
  const std::string out = Output("TMPDIR='" + tmp.string() + "' timeout 300 " + ScriptsDir() +
                                     "/fleet-demo --build-dir '" + build.string() + "' 2>'" +
                                     (tmp / "stderr.log").string() + "'",
                                 &status);
  std::string log;
  {
    int ignored = 0;
    log = Output("cat '" + (tmp / "stderr.log").string() + "'", &ignored);
  }
  ASSERT_EQ(status, 0) << log;
  const nlohmann::json report = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << "not JSON: " << out;
  ASSERT_EQ(report.size(), 1u) << out;
  const nlohmann::json& units = report.at("units");
  ASSERT_EQ(units.size(), 3u) << out;
  for (size_t i = 0; i < units.size(); ++i) {
    EXPECT_EQ(units[i].at("unit"), "unit-" + std::to_string(i + 1));
    // Unit i runs i + 1 sessions of the demo program's 5 repetitions.
    EXPECT_EQ(units[i].at("sqlite_repetitions"), 5 * static_cast<int>(i + 2)) << out;
    EXPECT_EQ(units[i].at("hub_repetitions"), units[i].at("sqlite_repetitions")) << out;
  }
  // Its temporary directory is gone, and so is every process that ran in it.
  for (const auto& entry : fs::directory_iterator(tmp)) {
    EXPECT_EQ(entry.path().filename().string().rfind("vtherapist-fleet.", 0), std::string::npos)
        << entry.path();
  }
  // "flee[t]" matches the programs' paths but not this pgrep's own command line.
  int pgrep_status = 0;
  const std::string left =
      Output("pgrep -af '" + tmp.string() + "/vtherapist-flee[t]'", &pgrep_status);
  EXPECT_EQ(left, "");
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace vt::test
