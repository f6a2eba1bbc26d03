#include "daemon/store/session_store.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/store/schema.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

// A temporary directory unique to this test and process (ctest runs tests in parallel, and two
// build trees may run the same test at once); removed afterwards.
class SessionStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::TempDir(std::string("store_") + info->name() + "_" + std::to_string(getpid()));
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string DbPath() const { return (dir_ / "sessions.db").string(); }

  fs::path dir_;
};

SessionRecord MakeSession() {
  SessionRecord session;
  session.patient_id = "patient-0042";
  session.program = "shoulder week 3";
  session.started = "2024-05-01T09:30:00+02:00";
  session.clock = ClockKind::kVirtual;
  session.config_path = "/etc/vtherapist/vtherapist.toml";
  return session;
}

ExerciseRecord MakeExercise(int64_t session_id) {
  ExerciseRecord exercise;
  exercise.session_id = session_id;
  exercise.index = 2;
  exercise.name = "shoulder flexion";
  exercise.demonstration = "/usr/share/vtherapist/exercises/shoulder_flexion.bvh";
  exercise.prescription.amplitude = 0.8;
  exercise.prescription.hold_s = 2.5;
  exercise.prescription.wait_s = 1.25;
  exercise.prescription.speed = 0.75;
  exercise.prescription.repetitions = 10;
  exercise.sets = 3;
  exercise.target_rom_deg = 131.5;
  return exercise;
}

RepetitionRecord MakeRepetition(int64_t exercise_id, int index) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = index;
  r.start_s = 12.5 + index * 7.0;
  r.end_s = 18.75 + index * 7.0;
  r.parameters = {0.85, 2.0, 1.5, 0.9};
  r.metrics.trajectory_m = 0.0412;
  r.metrics.apex_m = 0.0237;
  r.metrics.hold_m = 0.0151;
  r.metrics.hold_completion = 0.875;
  r.metrics.rom_elevation_deg = 121.5;
  r.metrics.rom_plane_deg = 12.25;
  r.metrics.rom_plane = "sagittal";
  r.metrics.score = 84.5;
  r.metrics.score_text = "Good! Keep your elbow straight.";
  r.metrics.tracked = index % 2 == 0;
  r.metrics.target_rom_deg = 118.25;
  r.metrics.checks = {
      {"ElbowRight", "point", "ShoulderRight", 0.031, 1.25, true, "Keep your elbow straight"},
      {"WristRight", "plane", "ElbowRight", 0.012, 0.0, false, ""}};
  r.adaptation = {{"amplitude", 0.8, 0.85, "apex reached with margin"},
                  {"wait", 1.5, 1.25, "the patient was ready early"}};
  return r;
}

// Runs one query on `path` with a connection of its own and returns the first column of the
// first row as text ("" when no row).
std::string QueryText(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
      sqlite3_step(statement) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(statement, 0);
    if (text != nullptr) out = reinterpret_cast<const char*>(text);
  } else {
    ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
  }
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return out;
}

// Runs `sql` on `path` with a connection of its own.
void Exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK)
      << sql << ": " << (message != nullptr ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
}

mode_t ModeOf(const fs::path& path) {
  struct stat info {};
  EXPECT_EQ(stat(path.c_str(), &info), 0) << path;
  return info.st_mode & 07777;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void ExpectSameRepetition(const RepetitionRecord& a, const RepetitionRecord& b) {
  EXPECT_EQ(a.exercise_id, b.exercise_id);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.start_s, b.start_s);
  EXPECT_EQ(a.end_s, b.end_s);
  EXPECT_EQ(a.parameters.amplitude, b.parameters.amplitude);
  EXPECT_EQ(a.parameters.hold_s, b.parameters.hold_s);
  EXPECT_EQ(a.parameters.wait_s, b.parameters.wait_s);
  EXPECT_EQ(a.parameters.speed, b.parameters.speed);
  // NaN (not measured) must come back as NaN, everything else bit for bit.
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_TRUE(same(a.metrics.trajectory_m, b.metrics.trajectory_m));
  EXPECT_TRUE(same(a.metrics.apex_m, b.metrics.apex_m));
  EXPECT_TRUE(same(a.metrics.hold_m, b.metrics.hold_m));
  EXPECT_TRUE(same(a.metrics.hold_completion, b.metrics.hold_completion));
  EXPECT_TRUE(same(a.metrics.rom_elevation_deg, b.metrics.rom_elevation_deg));
  EXPECT_TRUE(same(a.metrics.rom_plane_deg, b.metrics.rom_plane_deg));
  EXPECT_EQ(a.metrics.rom_plane, b.metrics.rom_plane);
  EXPECT_TRUE(same(a.metrics.score, b.metrics.score));
  EXPECT_EQ(a.metrics.score_text, b.metrics.score_text);
  EXPECT_EQ(a.metrics.tracked, b.metrics.tracked);
  EXPECT_TRUE(same(a.metrics.target_rom_deg, b.metrics.target_rom_deg));
  ASSERT_EQ(a.metrics.checks.size(), b.metrics.checks.size());
  for (size_t i = 0; i < a.metrics.checks.size(); ++i) {
    const ConstraintCheckRecord& x = a.metrics.checks[i];
    const ConstraintCheckRecord& y = b.metrics.checks[i];
    EXPECT_EQ(x.joint, y.joint);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.reference, y.reference);
    EXPECT_TRUE(same(x.max_deviation_m, y.max_deviation_m));
    EXPECT_EQ(x.violated_s, y.violated_s);
    EXPECT_EQ(x.violated, y.violated);
    EXPECT_EQ(x.reminder, y.reminder);
  }
  ASSERT_EQ(a.adaptation.size(), b.adaptation.size());
  for (size_t i = 0; i < a.adaptation.size(); ++i) {
    EXPECT_EQ(a.adaptation[i].parameter, b.adaptation[i].parameter);
    EXPECT_TRUE(same(a.adaptation[i].from, b.adaptation[i].from));
    EXPECT_TRUE(same(a.adaptation[i].to, b.adaptation[i].to));
    EXPECT_EQ(a.adaptation[i].reason, b.adaptation[i].reason);
  }
}

TEST_F(SessionStoreTest, CreatesANewDatabaseAtTheLatestSchema) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  EXPECT_EQ(store->schema_version(), LatestSchemaVersion());
  EXPECT_EQ(store->path(), DbPath());
  auto integrity = store->IntegrityCheck();
  ASSERT_TRUE(integrity) << integrity.error().Message();
  EXPECT_EQ(*integrity, "ok");
  EXPECT_EQ(QueryText(DbPath(), "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(QueryText(DbPath(), "PRAGMA application_id"), std::to_string(kSessionDbApplicationId));
  EXPECT_EQ(QueryText(DbPath(), "PRAGMA user_version"), std::to_string(LatestSchemaVersion()));
}

TEST_F(SessionStoreTest, RoundTripsEveryField) {
  int64_t session_id = 0, exercise_id = 0;
  RepetitionRecord first = MakeRepetition(0, 0);
  RepetitionRecord second = MakeRepetition(0, 1);
  const EventRecord fault{0, 3.5, "fault", "sensor unplugged"};
  const EventRecord state{0, 4.25, "state", "paused -> running"};
  const SessionEnd end{"2024-05-01T09:52:10+02:00", SessionStatus::kStopped,
                       "7 of 10 repetitions, mean score 81"};
  {
    auto store = SessionStore::Open(DbPath());
    ASSERT_TRUE(store) << store.error().Message();
    auto session = store->BeginSession(MakeSession());
    ASSERT_TRUE(session) << session.error().Message();
    session_id = *session;
    auto exercise = store->BeginExercise(MakeExercise(session_id));
    ASSERT_TRUE(exercise) << exercise.error().Message();
    exercise_id = *exercise;
    first.exercise_id = second.exercise_id = exercise_id;
    // A metric not measured (NaN) and text with quotes, a line break and non-ASCII characters.
    second.metrics.rom_plane_deg = std::numeric_limits<double>::quiet_NaN();
    second.metrics.score_text = "Très bien — \"hold\" it\nlonger";
    second.metrics.checks.clear();
    second.adaptation.clear();
    ASSERT_TRUE(store->AddRepetition(first));
    ASSERT_TRUE(store->AddRepetition(second));
    for (EventRecord event : {fault, state}) {
      event.session_id = session_id;
      auto added = store->AddEvent(event);
      ASSERT_TRUE(added) << added.error().Message();
    }
    auto ended = store->EndSession(session_id, end);
    ASSERT_TRUE(ended) << ended.error().Message();
  }

  // Read back through a fresh connection, as the report tool would.
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions) << sessions.error().Message();
  ASSERT_EQ(sessions->size(), 1u);
  const StoredSession& s = sessions->front();
  EXPECT_EQ(s.id, session_id);
  const SessionRecord expected = MakeSession();
  EXPECT_EQ(s.record.patient_id, expected.patient_id);
  EXPECT_EQ(s.record.program, expected.program);
  EXPECT_EQ(s.record.started, expected.started);
  EXPECT_EQ(s.record.clock, ClockKind::kVirtual);
  EXPECT_EQ(s.record.config_path, expected.config_path);
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(s.end->ended, end.ended);
  EXPECT_EQ(s.end->status, SessionStatus::kStopped);
  EXPECT_EQ(s.end->summary, end.summary);

  auto exercises = store->Exercises(session_id);
  ASSERT_TRUE(exercises) << exercises.error().Message();
  ASSERT_EQ(exercises->size(), 1u);
  const ExerciseRecord want = MakeExercise(session_id);
  const ExerciseRecord& got = exercises->front().record;
  EXPECT_EQ(exercises->front().id, exercise_id);
  EXPECT_EQ(got.session_id, session_id);
  EXPECT_EQ(got.index, want.index);
  EXPECT_EQ(got.name, want.name);
  EXPECT_EQ(got.demonstration, want.demonstration);
  EXPECT_EQ(got.prescription.amplitude, want.prescription.amplitude);
  EXPECT_EQ(got.prescription.hold_s, want.prescription.hold_s);
  EXPECT_EQ(got.prescription.wait_s, want.prescription.wait_s);
  EXPECT_EQ(got.prescription.speed, want.prescription.speed);
  EXPECT_EQ(got.sets, 3);
  EXPECT_EQ(got.target_rom_deg, 131.5);
  EXPECT_EQ(got.prescription.repetitions, want.prescription.repetitions);

  auto repetitions = store->Repetitions(exercise_id);
  ASSERT_TRUE(repetitions) << repetitions.error().Message();
  ASSERT_EQ(repetitions->size(), 2u);
  ExpectSameRepetition((*repetitions)[0].record, first);
  ExpectSameRepetition((*repetitions)[1].record, second);
  EXPECT_LT((*repetitions)[0].id, (*repetitions)[1].id);

  auto events = store->Events(session_id);
  ASSERT_TRUE(events) << events.error().Message();
  ASSERT_EQ(events->size(), 2u);
  EXPECT_EQ((*events)[0].record.session_id, session_id);
  EXPECT_EQ((*events)[0].record.time_s, fault.time_s);
  EXPECT_EQ((*events)[0].record.kind, fault.kind);
  EXPECT_EQ((*events)[0].record.detail, fault.detail);
  EXPECT_EQ((*events)[1].record.kind, state.kind);
  EXPECT_EQ((*events)[1].record.detail, state.detail);

  // Queries for what does not exist are empty, not errors.
  auto none = store->Repetitions(exercise_id + 100);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
}

TEST_F(SessionStoreTest, RefusesRecordsWhoseParentIsMissing) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  auto exercise = store->BeginExercise(MakeExercise(/*session_id=*/77));
  ASSERT_FALSE(exercise);
  EXPECT_NE(exercise.error().reason.find("FOREIGN KEY"), std::string::npos)
      << exercise.error().Message();
  EXPECT_EQ(exercise.error().file, DbPath());
  EXPECT_FALSE(store->AddRepetition(MakeRepetition(/*exercise_id=*/5, 0)));
  EXPECT_FALSE(store->AddEvent(EventRecord{9, 1.0, "button", "start"}));
  // A refused write leaves no transaction open: the next one works.
  auto session = store->BeginSession(MakeSession());
  ASSERT_TRUE(session) << session.error().Message();
  EXPECT_TRUE(store->BeginExercise(MakeExercise(*session)));
}

TEST_F(SessionStoreTest, ARefusedRepetitionLeavesNoneOfItsChecksOrChanges) {
  {
    auto store = SessionStore::Open(DbPath());
    ASSERT_TRUE(store) << store.error().Message();
    auto added = store->AddRepetition(MakeRepetition(/*exercise_id=*/7, 0));
    ASSERT_FALSE(added);
    auto session = store->BeginSession(MakeSession());
    ASSERT_TRUE(session);
    auto exercise = store->BeginExercise(MakeExercise(*session));
    ASSERT_TRUE(exercise);
    ASSERT_TRUE(store->AddRepetition(MakeRepetition(*exercise, 0)));
  }
  // One repetition, two checks and two changes: the refused one's rows were rolled back with it.
  EXPECT_EQ(QueryText(DbPath(), "SELECT count(*) FROM repetitions"), "1");
  EXPECT_EQ(QueryText(DbPath(), "SELECT count(*) FROM constraint_checks"), "2");
  EXPECT_EQ(QueryText(DbPath(), "SELECT count(*) FROM adaptation_changes"), "2");
}

TEST_F(SessionStoreTest, EndsASessionOnlyOnce) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  auto session = store->BeginSession(MakeSession());
  ASSERT_TRUE(session);
  const SessionEnd end{"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, "done"};
  EXPECT_TRUE(store->EndSession(*session, end));
  auto again = store->EndSession(*session, end);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().reason.find("already ended"), std::string::npos);
  EXPECT_FALSE(store->EndSession(*session + 1, end));
}

TEST_F(SessionStoreTest, EndsOpenSessionsAsInterrupted) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  auto ended = store->BeginSession(MakeSession());
  auto open = store->BeginSession(MakeSession());
  ASSERT_TRUE(ended && open);
  ASSERT_TRUE(
      store->EndSession(*ended, {"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, "done"}));
  auto count = store->EndOpenSessionsAsInterrupted("2024-05-02T08:00:00+02:00");
  ASSERT_TRUE(count) << count.error().Message();
  EXPECT_EQ(*count, 1);
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions);
  ASSERT_EQ(sessions->size(), 2u);
  EXPECT_EQ((*sessions)[0].end->status, SessionStatus::kCompleted);
  ASSERT_TRUE((*sessions)[1].end.has_value());
  EXPECT_EQ((*sessions)[1].end->status, SessionStatus::kInterrupted);
  EXPECT_EQ((*sessions)[1].end->ended, "2024-05-02T08:00:00+02:00");
}

// A database as version 1 of this program left it: the first migration only (migrations are
// append-only, so its text is what shipped), with a session, an exercise and a repetition whose
// constraint checks were a JSON text and its adaptation a text log.
void WriteVersion1Database(const std::string& path) {
  Exec(path, std::string("PRAGMA journal_mode = WAL;") + SchemaMigrations()[0].sql +
                 "PRAGMA application_id = " + std::to_string(kSessionDbApplicationId) +
                 "; PRAGMA user_version = 1;"
                 "INSERT INTO sessions (patient_id, program, started, clock, config_path) "
                 "VALUES ('p1', 'old program', '2023-01-01T08:00:00Z', 'monotonic', 'a.toml');"
                 "INSERT INTO exercises (session_id, position, name, demonstration, amplitude, "
                 "hold_s, wait_s, speed, repetitions) VALUES (1, 0, 'abduction', 'a.bvh', 1.0, "
                 "0.0, 1.0, 1.0, 3);"
                 "INSERT INTO repetitions (exercise_id, position, start_s, end_s, amplitude, "
                 "hold_s, wait_s, speed, trajectory_m, apex_m, hold_m, hold_completion, "
                 "rom_elevation_deg, rom_plane_deg, rom_plane, score, score_text, violations, "
                 "adaptation_log) VALUES (1, 0, 1.0, 6.0, 1.0, 0.0, 1.0, 1.0, 0.05, 0.04, NULL, "
                 "NULL, 95.0, 3.0, 'frontal', 77.0, 'Good', "
                 "'[{\"joint\":\"ElbowLeft\",\"type\":\"point\",\"reference\":\"ShoulderLeft\","
                 "\"max_deviation_m\":0.04,\"violated_s\":1.5,\"violated\":true,"
                 "\"reminder\":\"Keep your elbow straight\"}]', "
                 "'amplitude 1 -> 0.9: too far' || char(10) || 'hold 0 -> 0.5: steady');");
}

// What version 1 wrote, as the latest schema reads it.
void ExpectVersion1Rows(SessionStore& store) {
  auto sessions = store.Sessions();
  ASSERT_TRUE(sessions) << sessions.error().Message();
  ASSERT_EQ(sessions->size(), 1u);
  EXPECT_EQ((*sessions)[0].record.program, "old program");
  EXPECT_FALSE((*sessions)[0].end.has_value());
  auto exercises = store.Exercises(1);
  ASSERT_TRUE(exercises);
  ASSERT_EQ(exercises->size(), 1u);
  EXPECT_EQ((*exercises)[0].record.sets, 1);
  EXPECT_TRUE(std::isnan((*exercises)[0].record.target_rom_deg));
  auto repetitions = store.Repetitions(1);
  ASSERT_TRUE(repetitions);
  ASSERT_EQ(repetitions->size(), 1u);
  const RepetitionRecord& r = (*repetitions)[0].record;
  EXPECT_EQ(r.metrics.rom_plane, "frontal");
  EXPECT_TRUE(std::isnan(r.metrics.hold_m));
  EXPECT_TRUE(r.metrics.tracked);
  EXPECT_TRUE(std::isnan(r.metrics.target_rom_deg));
  ASSERT_EQ(r.metrics.checks.size(), 1u);
  EXPECT_EQ(r.metrics.checks[0].joint, "ElbowLeft");
  EXPECT_EQ(r.metrics.checks[0].type, "point");
  EXPECT_EQ(r.metrics.checks[0].reference, "ShoulderLeft");
  EXPECT_DOUBLE_EQ(r.metrics.checks[0].max_deviation_m, 0.04);
  EXPECT_DOUBLE_EQ(r.metrics.checks[0].violated_s, 1.5);
  EXPECT_TRUE(r.metrics.checks[0].violated);
  EXPECT_EQ(r.metrics.checks[0].reminder, "Keep your elbow straight");
  // Each line of the old log is kept whole, in order, as a change without a parameter.
  ASSERT_EQ(r.adaptation.size(), 2u);
  EXPECT_EQ(r.adaptation[0].parameter, "");
  EXPECT_EQ(r.adaptation[0].reason, "amplitude 1 -> 0.9: too far");
  EXPECT_EQ(r.adaptation[1].reason, "hold 0 -> 0.5: steady");
}

TEST_F(SessionStoreTest, MigratesAVersion1Database) {
  const std::string path = DbPath();
  WriteVersion1Database(path);
  ASSERT_EQ(QueryText(path, "PRAGMA user_version"), "1");
  ASSERT_EQ(QueryText(path, "SELECT count(*) FROM sqlite_schema WHERE type = 'index'"), "0");

  auto store = SessionStore::Open(path);
  ASSERT_TRUE(store) << store.error().Message();
  EXPECT_EQ(store->schema_version(), LatestSchemaVersion());
  EXPECT_EQ(QueryText(path, "PRAGMA user_version"), std::to_string(LatestSchemaVersion()));
  EXPECT_EQ(
      QueryText(path, "SELECT name FROM sqlite_schema WHERE name = 'repetitions_by_exercise'"),
      "repetitions_by_exercise");

  // What version 1 wrote reads back, and new writes go on from it.
  ExpectVersion1Rows(*store);
  EXPECT_TRUE(store->AddRepetition(MakeRepetition(1, 1)));
  auto integrity = store->IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
}

TEST_F(SessionStoreTest, OpensAnOldDatabaseReadOnlyWithoutChangingIt) {
  const std::string path = DbPath();
  WriteVersion1Database(path);
  auto store = SessionStore::OpenReadOnly(path);
  ASSERT_TRUE(store) << store.error().Message();
  EXPECT_TRUE(store->read_only());
  EXPECT_EQ(store->file_schema_version(), 1);
  EXPECT_EQ(store->schema_version(), LatestSchemaVersion());
  ExpectVersion1Rows(*store);
  // The file is as it was (migrated in memory only), and no write reaches it.
  EXPECT_EQ(QueryText(path, "PRAGMA user_version"), "1");
  auto added = store->AddRepetition(MakeRepetition(1, 1));
  ASSERT_FALSE(added);
  EXPECT_NE(added.error().reason.find("read-only"), std::string::npos) << added.error().Message();
  EXPECT_FALSE(store->BeginSession(MakeSession()));
  auto repetitions = store->Repetitions(1);
  ASSERT_TRUE(repetitions);
  EXPECT_EQ(repetitions->size(), 1u);
}

TEST_F(SessionStoreTest, OpensACurrentDatabaseReadOnly) {
  {
    auto store = SessionStore::Open(DbPath());
    ASSERT_TRUE(store) << store.error().Message();
    auto session = store->BeginSession(MakeSession());
    ASSERT_TRUE(session);
    auto exercise = store->BeginExercise(MakeExercise(*session));
    ASSERT_TRUE(exercise);
    ASSERT_TRUE(store->AddRepetition(MakeRepetition(*exercise, 0)));
  }
  auto store = SessionStore::OpenReadOnly(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  EXPECT_EQ(store->file_schema_version(), LatestSchemaVersion());
  auto repetitions = store->Repetitions(1);
  ASSERT_TRUE(repetitions) << repetitions.error().Message();
  ASSERT_EQ(repetitions->size(), 1u);
  ExpectSameRepetition(MakeRepetition(1, 0), (*repetitions)[0].record);
  EXPECT_FALSE(store->AddEvent(EventRecord{1, 1.0, "button", "start"}));
  EXPECT_FALSE(SessionStore::OpenReadOnly(DbPath() + ".missing"));
}

TEST_F(SessionStoreTest, RefusesADatabaseFromANewerSchema) {
  const std::string path = DbPath();
  { ASSERT_TRUE(SessionStore::Open(path)); }
  const int newer = LatestSchemaVersion() + 1;
  Exec(path, "PRAGMA user_version = " + std::to_string(newer));

  auto store = SessionStore::Open(path);
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().file, path);
  EXPECT_NE(store.error().reason.find("newer"), std::string::npos) << store.error().Message();
  EXPECT_NE(store.error().reason.find(std::to_string(newer)), std::string::npos);
  // Left as it was, for the newer program.
  EXPECT_EQ(QueryText(path, "PRAGMA user_version"), std::to_string(newer));
}

TEST_F(SessionStoreTest, RefusesAFileThatIsNotADatabase) {
  const fs::path path = dir_ / "notes.db";
  std::string text;
  for (int i = 0; i < 200; ++i) text += "this is a text file, not an SQLite database\n";
  std::ofstream(path, std::ios::binary) << text;

  auto store = SessionStore::Open(path.string());
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().file, path.string());
  EXPECT_NE(store.error().Message().find(path.string()), std::string::npos);
  EXPECT_NE(store.error().reason.find("not a database"), std::string::npos)
      << store.error().Message();
  EXPECT_EQ(ReadAll(path), text) << "the file was changed";
}

TEST_F(SessionStoreTest, RefusesAnotherProgramsDatabase) {
  const std::string other = (dir_ / "other.db").string();
  Exec(other, "CREATE TABLE things (x INTEGER)");
  auto store = SessionStore::Open(other);
  ASSERT_FALSE(store);
  EXPECT_NE(store.error().reason.find("not a vtherapist session database"), std::string::npos)
      << store.error().Message();
  // Refused as found: not even switched to WAL.
  EXPECT_EQ(QueryText(other, "PRAGMA journal_mode"), "delete");

  const std::string tagged = (dir_ / "tagged.db").string();
  Exec(tagged, "PRAGMA application_id = 1234; PRAGMA user_version = 1;");
  auto refused = SessionStore::Open(tagged);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().reason.find("another program"), std::string::npos)
      << refused.error().Message();
}

TEST_F(SessionStoreTest, KeepsFilesPrivateToTheServiceUser) {
  // A lax umask, as a shell might have: the store must not depend on it.
  const mode_t previous = umask(022);
  const fs::path nested = dir_ / "state" / "vtherapist";
  const fs::path path = nested / "sessions.db";
  {
    auto store = SessionStore::Open(path.string());
    umask(previous);
    ASSERT_TRUE(store) << store.error().Message();
    auto session = store->BeginSession(MakeSession());
    ASSERT_TRUE(session);
    // While the store is open, its WAL and shared-memory files exist.
    EXPECT_EQ(ModeOf(path), 0600u);
    EXPECT_EQ(ModeOf(path.string() + "-wal"), 0600u);
    EXPECT_EQ(ModeOf(path.string() + "-shm"), 0600u);
  }
  EXPECT_EQ(ModeOf(dir_ / "state"), 0700u);
  EXPECT_EQ(ModeOf(nested), 0700u);
  EXPECT_EQ(umask(previous), previous) << "Open must restore the umask";

  // An existing database with lax permissions is made private at open.
  ASSERT_EQ(chmod(path.c_str(), 0644), 0);
  {
    auto store = SessionStore::Open(path.string());
    ASSERT_TRUE(store) << store.error().Message();
    EXPECT_EQ(ModeOf(path), 0600u);
  }
}

TEST_F(SessionStoreTest, SchemaHasNoColumnThatCouldHoldAnImage) {
  // DESIGN.md: the unit never stores camera images; no BLOB (or untyped) column exists. SQLite's
  // own sqlite_sequence (the outbox's AUTOINCREMENT: a name and an integer per table) is not ours.
  const std::string path = DbPath();
  { ASSERT_TRUE(SessionStore::Open(path)); }
  EXPECT_EQ(QueryText(path,
                      "SELECT count(*) FROM sqlite_schema AS t, pragma_table_info(t.name) AS c "
                      "WHERE t.type = 'table' AND t.name NOT LIKE 'sqlite\\_%' ESCAPE '\\' "
                      "AND c.type NOT IN ('INTEGER', 'REAL', 'TEXT')"),
            "0");
  EXPECT_EQ(QueryText(path,
                      "SELECT count(*) FROM sqlite_schema WHERE type = 'table' "
                      "AND name NOT LIKE 'sqlite\\_%' ESCAPE '\\'"),
            "8");
}

TEST_F(SessionStoreTest, MovedFromStoreRefusesCalls) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  SessionStore moved = std::move(*store);
  EXPECT_TRUE(moved.BeginSession(MakeSession()));
  auto refused = store->BeginSession(MakeSession());
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().reason.find("moved from"), std::string::npos);
  EXPECT_FALSE(store->Sessions());
}

TEST_F(SessionStoreTest, RefusesAnEmptyPathAndAnUnopenableOne) {
  EXPECT_FALSE(SessionStore::Open(""));
  // The database path is an existing directory.
  auto store = SessionStore::Open(dir_.string());
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().file, dir_.string());
}

TEST_F(SessionStoreTest, ASecondConnectionReadsWhatTheFirstCommitted) {
  // The report tool opens the database while the service writes to it.
  auto service = SessionStore::Open(DbPath());
  auto report = SessionStore::Open(DbPath());
  ASSERT_TRUE(service) << service.error().Message();
  ASSERT_TRUE(report) << report.error().Message();
  auto session = service->BeginSession(MakeSession());
  ASSERT_TRUE(session);
  auto sessions = report->Sessions();
  ASSERT_TRUE(sessions) << sessions.error().Message();
  ASSERT_EQ(sessions->size(), 1u);
  EXPECT_EQ(sessions->front().id, *session);
}

// Reads one int64 from `fd`, waiting at most `timeout_ms`; false on EOF, error or timeout.
bool ReadInt64(int fd, int64_t* value, int timeout_ms) {
  pollfd waiting{fd, POLLIN, 0};
  if (poll(&waiting, 1, timeout_ms) <= 0) return false;
  return read(fd, value, sizeof(*value)) == static_cast<ssize_t>(sizeof(*value));
}

// The child: opens the store, reports the exercise id, then commits repetitions forever and
// reports each index after AddRepetition returned. Never returns.
[[noreturn]] void CommitRepetitionsUntilKilled(const std::string& path, int report_fd) {
  alarm(60);  // never outlive a parent that failed to kill it
  auto store = SessionStore::Open(path);
  if (!store) _exit(2);
  auto session = store->BeginSession(MakeSession());
  if (!session) _exit(3);
  auto exercise = store->BeginExercise(MakeExercise(*session));
  if (!exercise) _exit(4);
  int64_t id = *exercise;
  if (write(report_fd, &id, sizeof(id)) != static_cast<ssize_t>(sizeof(id))) _exit(5);
  for (int64_t index = 0;; ++index) {
    if (!store->AddRepetition(MakeRepetition(*exercise, static_cast<int>(index)))) _exit(6);
    if (write(report_fd, &index, sizeof(index)) != static_cast<ssize_t>(sizeof(index))) _exit(7);
  }
}

TEST_F(SessionStoreTest, KeepsEveryCommittedRepetitionThroughSigkill) {
  const std::string path = DbPath();
  // Several rounds on the same file: each kill lands at a different point of a transaction,
  // and each reopen must recover what the round before left.
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(pipe_fds[0]);
      CommitRepetitionsUntilKilled(path, pipe_fds[1]);
    }
    close(pipe_fds[1]);

    int64_t exercise_id = 0;
    std::vector<int64_t> reported;
    bool started = ReadInt64(pipe_fds[0], &exercise_id, 20000);
    int64_t index = 0;
    while (started && reported.size() < 5 && ReadInt64(pipe_fds[0], &index, 20000)) {
      reported.push_back(index);
    }
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    // What the child reported before it died was committed too.
    while (ReadInt64(pipe_fds[0], &index, 0)) reported.push_back(index);
    close(pipe_fds[0]);
    ASSERT_TRUE(started) << "the child could not start (status " << status << ")";
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended by itself, status " << status;
    ASSERT_GE(reported.size(), 5u);

    auto store = SessionStore::Open(path);
    ASSERT_TRUE(store) << store.error().Message();
    auto integrity = store->IntegrityCheck();
    ASSERT_TRUE(integrity) << integrity.error().Message();
    EXPECT_EQ(*integrity, "ok");
    auto repetitions = store->Repetitions(exercise_id);
    ASSERT_TRUE(repetitions) << repetitions.error().Message();
    // Every reported repetition is there; at most the one being written when the kill came
    // may be there too (committed, not yet reported). Each stored row is whole.
    ASSERT_GE(repetitions->size(), reported.size());
    EXPECT_LE(repetitions->size(), reported.size() + 1);
    for (size_t i = 0; i < repetitions->size(); ++i) {
      ExpectSameRepetition((*repetitions)[i].record,
                           MakeRepetition(exercise_id, static_cast<int>(i)));
    }
  }
}

}  // namespace
}  // namespace vt::daemon
