// End-to-end tests of the real vtherapistd binary (issue #5, "Must show").
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "daemon/store/session_store.h"
#include "daemon_process.h"
#include "stored_repetitions.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

using test::DaemonProcess;
using test::RunDaemon;

const std::string kConfigDir = vt::test::ConfigDir();
const std::string kShippedConfig = kConfigDir + "/vtherapist.toml";

std::filesystem::path Dir(const std::string& name) {
  return test::TempDir("vtherapistd_" + name + "_" + std::to_string(getpid()));
}

// A quick program on the shipped library and a healthy simulated patient: `extra` is appended
// inside [program.exercise].
std::string QuickConfig(bool auto_start, const std::string& exercise_extra = "") {
  return "[loop]\nrate_hz = 30\n"
         "[session]\ncountdown_s = 0\nrest_s = 1\ndone_s = 1\nauto_start = " +
         std::string(auto_start ? "true" : "false") +
         "\n[body_source]\nkind = \"simulated\"\npatient = \"" + kConfigDir +
         "/patients/healthy.toml\"\n"
         "[program]\nname = \"quick\"\nlibrary = \"" +
         kConfigDir +
         "/exercises\"\n"
         "[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\n"
         "amplitude = 0.9\nhold_s = 0.5\nwait_s = 0.5\nspeed = 2\nrepetitions = 8\n" +
         exercise_extra;
}

using test_fixture::AllRepetitions;

TEST(Vtherapistd, RunsTheShippedProgramOnTheVirtualClockTheSameTwice) {
  const auto dir = Dir("virtual");
  std::vector<std::string> outputs;
  std::vector<std::vector<Stored<RepetitionRecord>>> stored;
  for (const char* name : {"a.db", "b.db"}) {
    const std::string db = (dir / name).string();
    const auto run = RunDaemon(
        dir, {"--config", kShippedConfig, "--clock", "virtual", "--max-ticks", "3000", "--db", db});
    ASSERT_EQ(run.status, 0) << run.err;
    outputs.push_back(run.out);
    stored.push_back(AllRepetitions(db));
  }
  const nlohmann::json summary = nlohmann::json::parse(outputs[0]);
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0]["status"], "completed");
  EXPECT_EQ(summary[0]["clock"], "virtual");
  ASSERT_EQ(summary[0]["exercises"][0]["repetitions"].size(), 5u);
  EXPECT_EQ(outputs[0], outputs[1]);
  ASSERT_EQ(stored[0].size(), 5u);
  ASSERT_EQ(stored[1].size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    const RepetitionRecord& a = stored[0][i].record;
    const RepetitionRecord& b = stored[1][i].record;
    EXPECT_EQ(a.start_s, b.start_s);
    EXPECT_EQ(a.parameters.wait_s, b.parameters.wait_s);
    EXPECT_EQ(a.metrics.trajectory_m, b.metrics.trajectory_m);
    EXPECT_EQ(a.metrics.score, b.metrics.score);
    EXPECT_EQ(a.metrics.checks, b.metrics.checks);
    EXPECT_EQ(a.adaptation, b.adaptation);
  }
}

TEST(Vtherapistd, WithTheUplinkEnabledEveryResultIsInTheOutbox) {
  const auto dir = Dir("outbox");
  test::WriteText(dir / "site.key", "a site secret of at least 16 bytes");
  const std::string config = (dir / "unit.toml").string();
  test::WriteText(config, QuickConfig(true) +
                              "[uplink]\nenabled = true\nbroker_host = \"hub.clinic.lan\"\n"
                              "ca_file = \"ca.pem\"\ncert_file = \"unit.pem\"\n"
                              "key_file = \"unit.key\"\nsite_id = \"clinic\"\n"
                              "unit_id = \"unit-a\"\npseudonym_key_file = \"site.key\"\n");
  const std::string db = (dir / "s.db").string();
  const auto run =
      RunDaemon(dir, {"--config", config, "--clock", "virtual", "--max-ticks", "3000", "--db", db});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto repetitions = AllRepetitions(db);
  ASSERT_FALSE(repetitions.empty());
  auto store = SessionStore::OpenReadOnly(db);
  ASSERT_TRUE(store) << store.error().Message();
  auto rows = store->OutboxAfter(0, 1000);
  ASSERT_TRUE(rows);
  size_t observations = 0, encounters = 0, requests = 0;
  for (const OutboxRow& row : *rows) {
    const nlohmann::json resource = nlohmann::json::parse(row.entry.payload);
    EXPECT_EQ(resource["resourceType"], row.entry.resource_type);
    EXPECT_EQ(resource["subject"]["identifier"]["system"], "urn:vtherapist:site:clinic:patient");
    observations += row.entry.resource_type == "Observation";
    encounters += row.entry.resource_type == "Encounter";
    requests += row.entry.resource_type == "ServiceRequest";
  }
  EXPECT_EQ(observations, repetitions.size());
  EXPECT_EQ(requests, 1u);
  EXPECT_EQ(encounters, store->Sessions()->size());
  EXPECT_EQ(store->Outbox()->pending, static_cast<int64_t>(rows->size()));
}

TEST(Vtherapistd, EveryCompletedRepetitionSurvivesASigkill) {
  const auto dir = Dir("sigkill");
  const std::string config = (dir / "quick.toml").string();
  test::WriteText(config, QuickConfig(true));
  const std::string db = (dir / "sessions.db").string();
  DaemonProcess daemon(dir, {"--config", config, "--db", db});
  // Real clock: wait until the store holds two repetitions, then kill without warning.
  // The database is polled while the service creates it: an open that fails then (a reader can
  // catch the file between its tables and its schema version, see the session note) is retried.
  size_t seen = 0;
  ASSERT_TRUE(test::WaitFor(
      [&] {
        std::error_code ec;
        if (!std::filesystem::exists(db, ec)) return false;
        auto probe = SessionStore::Open(db);
        if (!probe.ok()) return false;
        seen = AllRepetitions(db).size();
        return seen >= 2;
      },
      60))
      << daemon.err();
  daemon.Signal(SIGKILL);
  EXPECT_EQ(daemon.Wait(), 128 + SIGKILL);
  const size_t after_kill = AllRepetitions(db).size();
  EXPECT_GE(after_kill, seen);

  // The next start finds the session open, marks it interrupted, and keeps every repetition.
  const auto restart =
      RunDaemon(dir, {"--config", config, "--db", db, "--clock", "virtual", "--max-ticks", "1"});
  ASSERT_EQ(restart.status, 0) << restart.err;
  EXPECT_NE(restart.err.find("marked interrupted"), std::string::npos) << restart.err;
  auto store = SessionStore::Open(db);
  ASSERT_TRUE(store.ok());
  EXPECT_EQ(*store->IntegrityCheck(), "ok");
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_GE(sessions->size(), 1u);
  ASSERT_TRUE(sessions->front().end.has_value());
  EXPECT_EQ(sessions->front().end->status, SessionStatus::kInterrupted);
  const auto reps = AllRepetitions(db);
  EXPECT_GE(reps.size(), after_kill);
  for (size_t i = 0; i < after_kill; ++i) EXPECT_EQ(reps[i].record.index, static_cast<int>(i));
}

TEST(Vtherapistd, ABadConfigurationAtStartExitsWithExConfigNamingFileLineAndKey) {
  const auto dir = Dir("badconfig");
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"syntax", "[loop\nrate_hz = 30\n", ":1:"},
      {"unknown-key", "[loop]\nrat_hz = 30\n", ":2: loop.rat_hz: unknown key"},
      {"range", "[loop]\nrate_hz = 1000\n", ":2: loop.rate_hz: 1000"},
      {"type", "[loop]\nrate_hz = \"fast\"\n", ":2: loop.rate_hz: expected a number"},
      {"enum", "[body_source]\nkind = \"kinect\"\n", ":2: body_source.kind:"},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / (c.name + ".toml")).string();
    test::WriteText(path, c.text + (c.name == "syntax" ? "" : QuickConfig(false).substr(0, 0)));
    const auto run = RunDaemon(dir, {"--config", path, "--db", (dir / "x.db").string()});
    EXPECT_EQ(run.status, 78) << c.name << ": " << run.err;
    EXPECT_NE(run.err.find(path + c.expected), std::string::npos) << c.name << ": " << run.err;
  }
  const auto missing = RunDaemon(dir, {"--config", (dir / "none.toml").string()});
  EXPECT_EQ(missing.status, 78);
  EXPECT_NE(missing.err.find("none.toml"), std::string::npos) << missing.err;
}

TEST(Vtherapistd, AReloadWithABadFileKeepsTheRunningConfiguration) {
  const auto dir = Dir("reload");
  const std::string config = (dir / "vt.toml").string();
  test::WriteText(config, QuickConfig(false));
  const std::string db = (dir / "sessions.db").string();
  DaemonProcess daemon(dir, {"--config", config, "--db", db});
  ASSERT_TRUE(test::WaitFor([&] { return daemon.err().find("buttons:") != std::string::npos; }, 20))
      << daemon.err();
  test::WriteText(config, "[loop]\nrate_hz = -5\n");
  daemon.Signal(SIGHUP);
  ASSERT_TRUE(
      test::WaitFor([&] { return daemon.err().find("reload rejected") != std::string::npos; }, 20))
      << daemon.err();
  EXPECT_NE(daemon.err().find(config + ":2: loop.rate_hz"), std::string::npos) << daemon.err();
  test::WriteText(config, QuickConfig(false));
  daemon.Signal(SIGHUP);
  ASSERT_TRUE(test::WaitFor(
      [&] { return daemon.err().find("configuration reloaded") != std::string::npos; }, 20))
      << daemon.err();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(), 0) << daemon.err();
  EXPECT_NE(daemon.err().find("stopping"), std::string::npos);
}

TEST(Vtherapistd, Sigusr1LogsTheTimingsSoFarAndTheStopReportCountsOnlyTheTicksAfter) {
  const auto dir = Dir("sigusr1");
  const std::string config = (dir / "vt.toml").string();
  test::WriteText(config, QuickConfig(false));
  DaemonProcess daemon(dir, {"--config", config, "--db", (dir / "sessions.db").string()});
  ASSERT_TRUE(test::WaitFor([&] { return daemon.err().find("buttons:") != std::string::npos; }, 20))
      << daemon.err();
  daemon.Signal(SIGUSR1);
  ASSERT_TRUE(test::WaitFor(
      [&] { return daemon.err().find("the timings start over") != std::string::npos; }, 20))
      << daemon.err();
  EXPECT_NE(daemon.err().find("vtherapistd: SIGUSR1: "), std::string::npos) << daemon.err();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(), 0) << daemon.err();
  // "vtherapistd: N ticks (timed: the M since SIGUSR1); capture p50 ...", with M < N.
  const std::string err = daemon.err();
  const size_t at = err.find(" since SIGUSR1); ");
  ASSERT_NE(at, std::string::npos) << err;
  const size_t line = err.rfind("vtherapistd: ", at);
  long long total = 0, timed = 0;
  ASSERT_EQ(
      std::sscanf(err.c_str() + line, "vtherapistd: %lld ticks (timed: the %lld", &total, &timed),
      2)
      << err.substr(line);
  EXPECT_GT(total, 0);
  EXPECT_LT(timed, total);
  EXPECT_NE(err.find("capture p50", at), std::string::npos) << err;
}

TEST(Vtherapistd, TellsSystemdReadyWatchdogStatusAndStopping) {
  const auto dir = Dir("notify");
  const std::string socket_path = (dir / "notify").string();
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, socket_path.c_str(), sizeof(address.sun_path) - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  const std::string config = (dir / "vt.toml").string();
  test::WriteText(config, QuickConfig(true));
  // 90 ticks at 30 Hz (3 s) with a 1 s watchdog: a kick every 0.5 s.
  const auto run =
      RunDaemon(dir, {"--config", config, "--db", (dir / "s.db").string(), "--max-ticks", "90"},
                {"NOTIFY_SOCKET=" + socket_path, "WATCHDOG_USEC=1000000"});
  ASSERT_EQ(run.status, 0) << run.err;
  std::vector<std::string> messages;
  char buffer[4096];
  for (ssize_t n; (n = recv(fd, buffer, sizeof buffer, 0)) > 0;) {
    messages.emplace_back(buffer, static_cast<size_t>(n));
  }
  close(fd);
  int ready = 0, watchdog = 0, status = 0, stopping = 0;
  for (const std::string& m : messages) {
    ready += m == "READY=1";
    watchdog += m == "WATCHDOG=1";
    stopping += m == "STOPPING=1";
    if (m.rfind("STATUS=", 0) == 0) {
      ++status;
      EXPECT_NE(m.find("overruns"), std::string::npos) << m;
    }
  }
  EXPECT_EQ(ready, 1);
  EXPECT_GE(watchdog, 5);
  EXPECT_LE(watchdog, 8);
  EXPECT_GE(status, 2);
  EXPECT_EQ(stopping, 1);
  EXPECT_EQ(messages.front(), "READY=1");
  EXPECT_EQ(messages.back().rfind("STOPPING=1", 0), 0u);
}

}  // namespace
}  // namespace vt::daemon
