// Power cuts (issue #9, RELIABILITY.md "Faults"): the real vtherapistd runs a session on the
// virtual clock with a simulated patient and is killed with SIGKILL at 50 moments drawn from a
// seeded generator over the whole run (start-up, the session, its commits, its end), then
// started again on the same database. After every kill the database passes
// PRAGMA integrity_check and its repetitions only grow: none seen before is gone or changed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "daemon/store/session_store.h"
#include "daemon_process.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

using Clock = std::chrono::steady_clock;

// The kills, and the seed their moments are drawn from: the same seed gives the same delays
// (where a delay lands in the session depends on this machine's speed, calibrated below); a
// failure names the kill and its delay.
constexpr int kKills = 50;
constexpr unsigned kSeed = 20261217;

const std::string kConfigDir = vt::test::ConfigDir();

// A session of kRepetitions repetitions on the shipped exercise. The virtual clock runs as fast
// as the machine allows; rate_hz, the holds and the waits set how many ticks (and so how much
// wall time: 0.2 to 0.6 s on this 2-core machine) the session takes, so that most kills land
// inside it rather than in start-up.
constexpr int kRepetitions = 20;
std::string PowerCutConfig() {
  return "[loop]\nrate_hz = 240\n"
         "[session]\ncountdown_s = 0\nrest_s = 1\ndone_s = 600\nauto_start = true\n"
         "[body_source]\nkind = \"simulated\"\npatient = \"" +
         kConfigDir +
         "/patients/healthy.toml\"\n"
         "[program]\nname = \"power-cut\"\nlibrary = \"" +
         kConfigDir +
         "/exercises\"\n"
         "[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\n"
         "amplitude = 0.9\nhold_s = 2\nwait_s = 2\nspeed = 1\nrepetitions = " +
         std::to_string(kRepetitions) + "\n";
}

// What the database holds after a kill.
struct StoreState {
  std::string integrity;                              // PRAGMA integrity_check
  std::vector<Stored<RepetitionRecord>> repetitions;  // all of them, in id order
  // The newest session: its repetitions, and whether it has ended.
  size_t last_session_repetitions = 0;
  bool last_session_ended = false;
};

StoreState ReadStore(const std::string& db) {
  StoreState state;
  auto store = SessionStore::Open(db);
  EXPECT_TRUE(store.ok()) << (store.ok() ? "" : store.error().Message());
  if (!store.ok()) return state;
  auto check = store->IntegrityCheck();
  state.integrity = check.ok() ? *check : check.error().Message();
  auto sessions = store->Sessions();
  EXPECT_TRUE(sessions.ok());
  if (!sessions.ok()) return state;
  for (const StoredSession& s : *sessions) {
    auto exercises = store->Exercises(s.id);
    EXPECT_TRUE(exercises.ok());
    if (!exercises.ok()) continue;
    state.last_session_repetitions = 0;
    state.last_session_ended = s.end.has_value();
    for (const auto& e : *exercises) {
      auto reps = store->Repetitions(e.id);
      EXPECT_TRUE(reps.ok());
      if (!reps.ok()) continue;
      state.repetitions.insert(state.repetitions.end(), reps->begin(), reps->end());
      state.last_session_repetitions += reps->size();
    }
  }
  return state;
}

bool SameRepetition(const Stored<RepetitionRecord>& a, const Stored<RepetitionRecord>& b) {
  const RepetitionRecord& x = a.record;
  const RepetitionRecord& y = b.record;
  return a.id == b.id && x.exercise_id == y.exercise_id && x.index == y.index &&
         x.start_s == y.start_s && x.end_s == y.end_s &&
         x.parameters.amplitude == y.parameters.amplitude &&
         x.parameters.wait_s == y.parameters.wait_s &&
         x.metrics.trajectory_m == y.metrics.trajectory_m && x.metrics.score == y.metrics.score &&
         x.metrics.checks == y.metrics.checks && x.adaptation == y.adaptation;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(PowerCut, FiftySigkillsLeaveASoundDatabaseWhoseRepetitionsOnlyGrow) {
  const auto started = Clock::now();
  const auto dir = test::TempDir("power_cut_" + std::to_string(getpid()));
  const std::string config = (dir / "power-cut.toml").string();
  test::WriteText(config, PowerCutConfig());
  const std::string db = (dir / "sessions.db").string();
  // The run never ends by itself before its kill: after the session the "Well done" screen
  // stays (done_s) and max-ticks is far off.
  const std::vector<std::string> args = {"--config", config,    "--db",        db,
                                         "--clock",  "virtual", "--max-ticks", "50000000"};

  // A whole session first, on a database of its own: how long start-up and session take here
  // (wall time), so that the kill moments cover them. Its journal line "-> done" marks the end.
  const auto calibration_dir = dir / "calibration";
  std::filesystem::create_directories(calibration_dir);
  const auto calibration_start = Clock::now();
  double session_s = 0;
  {
    std::vector<std::string> calibration_args = args;
    calibration_args[3] = (calibration_dir / "sessions.db").string();
    test::DaemonProcess daemon(calibration_dir, calibration_args);
    ASSERT_TRUE(
        test::WaitFor([&] { return daemon.err().find("-> done") != std::string::npos; }, 60))
        << daemon.err();
    session_s = SecondsSince(calibration_start);
    daemon.Signal(SIGKILL);
    daemon.Wait();
    const StoreState whole = ReadStore(calibration_args[3]);
    ASSERT_EQ(whole.integrity, "ok");
    ASSERT_EQ(whole.last_session_repetitions, static_cast<size_t>(kRepetitions));
  }

  // Moments over start-up, the session and a tenth after its end (its last commits).
  std::mt19937 random(kSeed);
  std::uniform_real_distribution<double> moment(0.0, 1.1 * session_s);
  std::vector<Stored<RepetitionRecord>> seen;
  int killed = 0, mid_session = 0, grew = 0;
  for (int kill = 0; kill < kKills; ++kill) {
    const double delay_s = moment(random);
    const size_t before = seen.size();
    {
      test::DaemonProcess daemon(dir, args);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
      daemon.Signal(SIGKILL);
      const int status = daemon.Wait();
      ASSERT_EQ(status, 128 + SIGKILL) << "kill " << kill << ": " << daemon.err();
      ++killed;
    }
    const StoreState now = ReadStore(db);
    ASSERT_EQ(now.integrity, "ok") << "kill " << kill << " after " << delay_s << " s";
    ASSERT_GE(now.repetitions.size(), before) << "kill " << kill << " after " << delay_s << " s";
    for (size_t i = 0; i < before; ++i) {
      ASSERT_TRUE(SameRepetition(now.repetitions[i], seen[i]))
          << "kill " << kill << " after " << delay_s << " s: repetition " << i << " changed";
    }
    grew += now.repetitions.size() > before ? 1 : 0;
    // Cut short: the newest session is open and has some but not all of its repetitions.
    mid_session += !now.last_session_ended && now.last_session_repetitions > 0 &&
                           now.last_session_repetitions < static_cast<size_t>(kRepetitions)
                       ? 1
                       : 0;
    seen = now.repetitions;
  }
  // The next start finds the last kill's session open and marks it interrupted; the store keeps
  // every repetition.
  const auto last = test::RunDaemon(
      dir, {"--config", config, "--db", db, "--clock", "virtual", "--max-ticks", "1"});
  ASSERT_EQ(last.status, 0) << last.err;
  const StoreState final_state = ReadStore(db);
  EXPECT_EQ(final_state.integrity, "ok");
  ASSERT_GE(final_state.repetitions.size(), seen.size());
  EXPECT_TRUE(final_state.last_session_ended);

  // Most moments fall inside the session (the test would prove little otherwise).
  EXPECT_GE(mid_session, kKills / 4);
  std::printf(
      "power cut: session %.2f s (wall); %d kills, each followed by integrity_check ok; %d cut a "
      "session short, %d stored new repetitions; repetitions 0 -> %zu, none lost or changed; "
      "%.1f s in all\n",
      session_s, killed, mid_session, grew, final_state.repetitions.size(), SecondsSince(started));
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
}

}  // namespace
}  // namespace vt::daemon
