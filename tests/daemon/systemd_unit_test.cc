// Checks the shipped unit, systemd/vtherapistd.service, with systemd's own tools: it must
// verify cleanly and its security exposure must stay at most 2.0 ("OK").
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUnitName = "vtherapistd.service";
constexpr const char* kShippedExecStart =
    "ExecStart=/usr/bin/vtherapistd --config /etc/vtherapist/vtherapist.toml "
    "--db /var/lib/vtherapist/sessions.db";
// The most exposure the unit may have (systemd-analyze security: up to 2.0 is "OK").
constexpr double kMaxExposure = 2.0;

struct CommandResult {
  int exit_status = -1;
  std::string output;  // standard output and standard error together
};

CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class SystemdUnitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (RunCommand("systemd-analyze --version").exit_status != 0) {
      GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
    }
    shipped_ = fs::path(vt::test::SystemdDir()) / kUnitName;
    text_ = ReadFile(shipped_);
    ASSERT_FALSE(text_.empty()) << "cannot read " << shipped_;
    // `systemd-analyze verify` fails a unit whose ExecStart= program does not exist, and
    // vtherapistd is not installed where the tests run: check a copy that starts /bin/true
    // instead, every other line unchanged.
    const size_t at = text_.find(kShippedExecStart);
    ASSERT_NE(at, std::string::npos) << shipped_ << " lacks the line " << kShippedExecStart;
    std::string copy = text_;
    copy.replace(at, std::string("ExecStart=/usr/bin/vtherapistd").size(), "ExecStart=/bin/true");
    dir_ = test::TempDir(
        "unit_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
        "_" + std::to_string(getpid()));
    unit_ = dir_ / kUnitName;  // the file name is the unit name: keep it
    std::ofstream(unit_) << copy;
  }
  void TearDown() override {
    std::error_code ignored;
    if (!dir_.empty()) fs::remove_all(dir_, ignored);
  }

  fs::path shipped_, dir_, unit_;
  std::string text_;
};

TEST_F(SystemdUnitTest, VerifiesWithoutAnyMessage) {
  // verify exits 0 on some bad values (an unknown key, a bad device name) and only prints a
  // warning, so any output at all is a failure.
  const CommandResult result = RunCommand("systemd-analyze verify '" + unit_.string() + "'");
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_EQ(result.output, "");
}

TEST_F(SystemdUnitTest, SecurityExposureIsAtMostTwo) {
  const CommandResult result =
      RunCommand("systemd-analyze security --offline=yes --no-pager '" + unit_.string() + "'");
  ASSERT_EQ(result.exit_status, 0) << result.output;
  // "→ Overall exposure level for vtherapistd.service: 0.9 SAFE 😀"
  const size_t line = result.output.find("Overall exposure level for ");
  ASSERT_NE(line, std::string::npos) << result.output;
  const size_t colon = result.output.find(": ", line);
  ASSERT_NE(colon, std::string::npos) << result.output;
  const char* number = result.output.c_str() + colon + 2;
  char* end = nullptr;
  const double exposure = std::strtod(number, &end);
  ASSERT_NE(end, number) << "no number in: " << result.output.substr(line, 80);
  EXPECT_LE(exposure, kMaxExposure) << result.output;
}

TEST_F(SystemdUnitTest, NotifiesAndRunsTheDaemonWithItsDatabase) {
  // The contract with daemon/: Type=notify with a watchdog, state in /var/lib/vtherapist.
  for (const char* line :
       {"Type=notify\n", "WatchdogSec=", "StateDirectory=vtherapist\n", "DynamicUser=yes\n",
        "ProtectSystem=strict\n", "CapabilityBoundingSet=\n", "DevicePolicy=closed\n"}) {
    EXPECT_NE(text_.find(line), std::string::npos) << "missing: " << line;
  }
}

}  // namespace
}  // namespace vt::daemon
