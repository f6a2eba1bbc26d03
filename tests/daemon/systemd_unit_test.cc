// Checks the shipped units, systemd/vtherapistd.service, systemd/vtherapist-uplink.service,
// systemd/vtherapist-hub.service and systemd/vtherapist-kiosk.service, with systemd's own tools:
// each must verify cleanly and its security exposure must stay at most 2.0 ("OK"); and the
// kiosk's user, systemd/vtherapist.sysusers, must be made by systemd-sysusers.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

// A shipped unit: its file name, the ExecStart= line it must have (its program's path first),
// and lines of its contract with the program.
struct ShippedUnit {
  const char* name;
  const char* program;
  const char* exec_start;
  std::vector<const char*> contract;
};

// What a test's name shows of its unit (instead of the struct's bytes).
void PrintTo(const ShippedUnit& unit, std::ostream* out) { *out << unit.name; }

const ShippedUnit kService = {
    "vtherapistd.service",
    "/usr/bin/vtherapistd",
    "ExecStart=/usr/bin/vtherapistd --config /etc/vtherapist/vtherapist.toml "
    "--db /var/lib/vtherapist/sessions.db",
    // Type=notify with a watchdog, state in /var/lib/vtherapist, no network.
    {"Type=notify\n", "WatchdogSec=", "StateDirectory=vtherapist\n", "DynamicUser=yes\n",
     "ProtectSystem=strict\n", "CapabilityBoundingSet=\n", "DevicePolicy=closed\n",
     "IPAddressDeny=any\n"}};
const ShippedUnit kUplink = {
    "vtherapist-uplink.service",
    "/usr/bin/vtherapist-uplink",
    "ExecStart=/usr/bin/vtherapist-uplink --config /etc/vtherapist/vtherapist.toml "
    "--db /var/lib/vtherapist/sessions.db",
    // The service's user and database, the network, and no device.
    {"User=vtherapist\n", "StateDirectory=vtherapist\n", "DynamicUser=yes\n",
     "PrivateDevices=yes\n", "DevicePolicy=closed\n", "CapabilityBoundingSet=\n",
     "RestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX\n"}};
const ShippedUnit kHub = {
    "vtherapist-hub.service",
    "/usr/bin/vtherapist-hub",
    "ExecStart=/usr/bin/vtherapist-hub --config /etc/vtherapist/hub.toml",
    // A user of its own (not the units' service's), the network, no device, and no restart
    // loop on a bad configuration.
    {"User=vtherapist-hub\n", "DynamicUser=yes\n", "PrivateDevices=yes\n", "DevicePolicy=closed\n",
     "CapabilityBoundingSet=\n", "RestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX\n",
     "RestartPreventExitStatus=78\n"}};
const ShippedUnit kKiosk = {
    "vtherapist-kiosk.service",
    "/usr/bin/cage",
    "ExecStart=/usr/bin/cage -d -- /usr/bin/vtherapistd --config /etc/vtherapist/vtherapist.toml "
    "--db /var/lib/vtherapist/sessions.db",
    // cage on tty1 in a logind session of the appliance's user, in place of the console's login
    // and of the headless service; the daemon's notifications come from cage's child; the daemon
    // is stopped before cage, and cage's exit 0 still restarts.
    {"PAMName=vtherapist-kiosk\n", "TTYPath=/dev/tty1\n", "StandardInput=tty-fail\n",
     "UtmpIdentifier=tty1\n", "Conflicts=getty@tty1.service vtherapistd.service\n", "Type=notify\n",
     "NotifyAccess=all\n", "WatchdogSec=", "ExecStop=/bin/sh -c 'pkill -TERM -P ${MAINPID};",
     "Restart=always\n", "User=vtherapist\n", "StateDirectory=vtherapist\n",
     "DevicePolicy=closed\n", "CapabilityBoundingSet=\n", "IPAddressDeny=any\n"}};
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

class SystemdUnitTest : public ::testing::TestWithParam<ShippedUnit> {
 protected:
  void SetUp() override {
    if (RunCommand("systemd-analyze --version").exit_status != 0) {
      GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
    }
    const ShippedUnit& unit = GetParam();
    shipped_ = fs::path(vt::test::SystemdDir()) / unit.name;
    text_ = ReadFile(shipped_);
    ASSERT_FALSE(text_.empty()) << "cannot read " << shipped_;
    // `systemd-analyze verify` fails a unit whose ExecStart= program does not exist, and the
    // programs are not installed where the tests run: check a copy that starts /bin/true
    // instead, every other line unchanged.
    const size_t at = text_.find(unit.exec_start);
    ASSERT_NE(at, std::string::npos) << shipped_ << " lacks the line " << unit.exec_start;
    std::string copy = text_;
    copy.replace(at, std::string("ExecStart=").size() + std::string(unit.program).size(),
                 "ExecStart=/bin/true");
    std::string test_name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : test_name) {
      if (c == '/') c = '_';
    }
    dir_ = test::TempDir("unit_" + test_name + "_" + std::to_string(getpid()));
    unit_ = dir_ / unit.name;  // the file name is the unit name: keep it
    std::ofstream(unit_) << copy;
  }
  void TearDown() override {
    std::error_code ignored;
    if (!dir_.empty()) fs::remove_all(dir_, ignored);
  }

  fs::path shipped_, dir_, unit_;
  std::string text_;
};

TEST_P(SystemdUnitTest, VerifiesWithoutAnyMessage) {
  // verify exits 0 on some bad values (an unknown key, a bad device name) and only prints a
  // warning, so any output at all is a failure.
  const CommandResult result = RunCommand("systemd-analyze verify '" + unit_.string() + "'");
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_EQ(result.output, "");
}

TEST_P(SystemdUnitTest, SecurityExposureIsAtMostTwo) {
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

TEST_P(SystemdUnitTest, KeepsItsContractWithTheProgram) {
  for (const char* line : GetParam().contract) {
    EXPECT_NE(text_.find(line), std::string::npos) << "missing: " << line;
  }
}

// Named by the unit (gtest names allow only letters, digits and '_').
std::string UnitTestName(const ::testing::TestParamInfo<ShippedUnit>& unit) {
  constexpr const char* kNames[] = {"Service", "Uplink", "Hub", "Kiosk"};
  return kNames[unit.index];
}

INSTANTIATE_TEST_SUITE_P(Shipped, SystemdUnitTest,
                         ::testing::Values(kService, kUplink, kHub, kKiosk), UnitTestName);

// The kiosk's user is static (logind and PAM know only users the system knows): systemd-sysusers
// makes it from systemd/vtherapist.sysusers, here in an empty root, saying nothing else.
TEST(SystemdSysusers, MakesTheAppliancesUser) {
  if (RunCommand("systemd-sysusers --version").exit_status != 0) {
    GTEST_SKIP() << "systemd-sysusers is not installed (Debian package systemd)";
  }
  const fs::path root = test::TempDir("sysusers_" + std::to_string(getpid()));
  fs::create_directories(root / "etc");
  const fs::path file = fs::path(vt::test::SystemdDir()) / "vtherapist.sysusers";
  const CommandResult result =
      RunCommand("systemd-sysusers --root='" + root.string() + "' '" + file.string() + "'");
  EXPECT_EQ(result.exit_status, 0) << result.output;
  EXPECT_EQ(result.output.find("gnor"), std::string::npos) << result.output;  // "ignoring"
  const std::string passwd = ReadFile(root / "etc/passwd");
  EXPECT_EQ(passwd.rfind("vtherapist:x:", 0), 0u) << passwd;
  EXPECT_NE(passwd.find(":/:/usr/sbin/nologin"), std::string::npos) << passwd;
  std::error_code ignored;
  fs::remove_all(root, ignored);
}

}  // namespace
}  // namespace vt::daemon
