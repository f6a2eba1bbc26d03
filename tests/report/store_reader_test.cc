#include "daemon/report/store_reader.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "daemon/store/schema.h"
#include "report_fixture.h"

namespace vt::daemon::report {
namespace {

namespace fs = std::filesystem;

class ReportStoreReader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        vt::test::TempDir(std::string("report_") + info->name() + "_" + std::to_string(getpid()));
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string DbPath() const { return (dir_ / "sessions.db").string(); }
  // Runs `sql` on the database at `path` (created when missing), outside the store.
  static void Exec(const std::string& path, const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    char* message = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
    EXPECT_EQ(rc, SQLITE_OK) << (message ? message : "");
    sqlite3_free(message);
    sqlite3_close(db);
  }

  fs::path dir_;
};

TEST_F(ReportStoreReader, ReadsEverySessionOfAStoreWrittenByTheService) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  auto data = ReadStore(DbPath(), "");
  ASSERT_TRUE(data) << data.error().Message();
  EXPECT_EQ(data->schema_version, LatestSchemaVersion());
  ASSERT_EQ(data->sessions.size(), 3u);
  // Oldest first, by start.
  EXPECT_EQ(data->sessions[0].session.record.started, "2024-05-01T09:30:00+02:00");
  EXPECT_EQ(data->sessions[1].session.record.patient_id, "p2");
  const SessionReport& first = data->sessions[0];
  ASSERT_EQ(first.exercises.size(), 1u);
  const ExerciseReport& exercise = first.exercises[0];
  EXPECT_EQ(exercise.record.prescription.repetitions, 3);
  EXPECT_DOUBLE_EQ(exercise.record.prescription.amplitude, 0.9);
  EXPECT_EQ(exercise.record.demonstration, test::ShippedDemonstration());
  ASSERT_EQ(exercise.repetitions.size(), 3u);
  const RepetitionReport& second = exercise.repetitions[1];
  EXPECT_EQ(second.record.index, 1);
  EXPECT_DOUBLE_EQ(second.record.parameters.amplitude, 0.85);
  EXPECT_DOUBLE_EQ(second.record.metrics.score, 70);
  EXPECT_DOUBLE_EQ(second.record.metrics.rom_elevation_deg, 75);
  const auto& checks = second.record.metrics.checks;
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_TRUE(checks[0].violated);
  EXPECT_EQ(checks[0].reminder, "Keep your elbow straight");
  EXPECT_DOUBLE_EQ(checks[0].max_deviation_m, 0.09);
  EXPECT_EQ(AdaptationLines(exercise.repetitions[0].record),
            (std::vector<std::string>{"amplitude 0.9 -> 0.85: apex missed by 9 cm",
                                      "wait 3 -> 3.5: slow"}));
  EXPECT_DOUBLE_EQ(exercise.record.target_rom_deg, 88.0);
  EXPECT_TRUE(exercise.rom_target_note.empty());
  EXPECT_DOUBLE_EQ(second.record.metrics.target_rom_deg, 85.0);
  ASSERT_TRUE(first.session.end);
  EXPECT_EQ(first.session.end->status, SessionStatus::kCompleted);
  ASSERT_EQ(first.events.size(), 1u);
  EXPECT_EQ(first.events[0].record.detail, "countdown");
  // A score not measured is stored as NULL and read back as NaN.
  EXPECT_TRUE(std::isnan(data->sessions[1].exercises[0].repetitions[0].record.metrics.score));
}

TEST_F(ReportStoreReader, ReadsOnlyThePatientAskedFor) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  auto data = ReadStore(DbPath(), "p1");
  ASSERT_TRUE(data) << data.error().Message();
  ASSERT_EQ(data->sessions.size(), 2u);
  for (const SessionReport& s : data->sessions) EXPECT_EQ(s.session.record.patient_id, "p1");
  EXPECT_EQ(data->patient_filter, "p1");
}

TEST_F(ReportStoreReader, APatientWithoutSessionsGivesAnEmptyReport) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  auto data = ReadStore(DbPath(), "nobody");
  ASSERT_TRUE(data) << data.error().Message();
  EXPECT_TRUE(data->sessions.empty());
}

TEST_F(ReportStoreReader, RefusesAMissingFileWithoutCreatingIt) {
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_EQ(data.error().file, DbPath());
  EXPECT_FALSE(fs::exists(DbPath()));
}

TEST_F(ReportStoreReader, RefusesAFileThatIsNotSqlite) {
  std::ofstream(DbPath()) << "session,score\n1,80\n";
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_EQ(data.error().file, DbPath());
  EXPECT_NE(data.error().reason.find("not a vtherapist session database"), std::string::npos)
      << data.error().reason;
}

TEST_F(ReportStoreReader, RefusesAnSqliteFileWithoutOurSchema) {
  Exec(DbPath(), "CREATE TABLE sessions (id INTEGER PRIMARY KEY, patient TEXT);");
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_EQ(data.error().file, DbPath());
  EXPECT_NE(data.error().reason.find("not a vtherapist session database"), std::string::npos)
      << data.error().reason;
}

TEST_F(ReportStoreReader, RefusesAnEmptySqliteFileWithOurIdButNoSchema) {
  Exec(DbPath(), "PRAGMA application_id = " + std::to_string(kSessionDbApplicationId) + ";");
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_NE(data.error().reason.find("without a schema"), std::string::npos) << data.error().reason;
}

TEST_F(ReportStoreReader, RefusesANewerSchemaNamingTheFile) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  Exec(DbPath(), "PRAGMA user_version = " + std::to_string(LatestSchemaVersion() + 1) + ";");
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_EQ(data.error().file, DbPath());
  EXPECT_NE(data.error().reason.find("newer"), std::string::npos) << data.error().reason;
}

TEST_F(ReportStoreReader, ReadsADatabaseOfAnOlderSchemaWithoutChangingIt) {
  // Version 3 as it shipped: constraint checks as a JSON text, the adaptation as a text log.
  std::string sql = "PRAGMA journal_mode = WAL;";
  for (int version = 1; version <= 3; ++version) sql += SchemaMigrations()[version - 1].sql;
  sql += "PRAGMA application_id = " + std::to_string(kSessionDbApplicationId) +
         "; PRAGMA user_version = 3;"
         "INSERT INTO sessions (patient_id, program, started, clock, config_path, ended, status, "
         "summary) VALUES ('p1', 'prog', '2024-05-01T09:30:00+02:00', 'virtual', 'a.toml', "
         "'2024-05-01T09:40:00+02:00', 'completed', '1 of 1');"
         "INSERT INTO exercises (session_id, position, name, demonstration, amplitude, hold_s, "
         "wait_s, speed, repetitions, sets) VALUES (1, 0, 'abduction', 'a.csv', 0.9, 2, 3, 1, 1, "
         "1);"
         "INSERT INTO repetitions (exercise_id, position, start_s, end_s, amplitude, hold_s, "
         "wait_s, speed, trajectory_m, apex_m, hold_m, hold_completion, rom_elevation_deg, "
         "rom_plane_deg, rom_plane, score, score_text, violations, adaptation_log) VALUES (1, 0, "
         "0, 7.5, 0.9, 2, 3, 1, 0.05, 0.04, 0.03, 0.9, 70, 10, 'abduction', 60, 'Good!', "
         "'[{\"joint\":\"ElbowRight\",\"type\":\"point\",\"reference\":\"ShoulderRight\","
         "\"max_deviation_m\":0.09,\"violated_s\":1.5,\"violated\":true,\"reminder\":\"Keep "
         "your elbow straight\"}]', 'amplitude 0.9 -> 0.85: apex missed' || char(10) || "
         "'wait 3 -> 3.5: slow');";
  Exec(DbPath(), sql);
  const auto size = fs::file_size(DbPath());

  auto data = ReadStore(DbPath(), "");
  ASSERT_TRUE(data) << data.error().Message();
  EXPECT_EQ(data->schema_version, 3);
  ASSERT_EQ(data->sessions.size(), 1u);
  ASSERT_EQ(data->sessions[0].exercises.size(), 1u);
  const ExerciseReport& exercise = data->sessions[0].exercises[0];
  // No target was stored then, and the report says so rather than inventing one.
  EXPECT_TRUE(std::isnan(exercise.record.target_rom_deg));
  EXPECT_NE(exercise.rom_target_note.find("schema version 3"), std::string::npos)
      << exercise.rom_target_note;
  ASSERT_EQ(exercise.repetitions.size(), 1u);
  const RepetitionRecord& r = exercise.repetitions[0].record;
  ASSERT_EQ(r.metrics.checks.size(), 1u);
  EXPECT_TRUE(r.metrics.checks[0].violated);
  EXPECT_EQ(r.metrics.checks[0].reminder, "Keep your elbow straight");
  EXPECT_EQ(AdaptationLines(r), (std::vector<std::string>{"amplitude 0.9 -> 0.85: apex missed",
                                                          "wait 3 -> 3.5: slow"}));
  // The file is left as it was: still version 3, for the service to migrate.
  EXPECT_EQ(fs::file_size(DbPath()), size);
  auto again = ReadStore(DbPath(), "");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->schema_version, 3);
}

TEST_F(ReportStoreReader, LeavesTheDatabaseUnchanged) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  const auto before = fs::last_write_time(DbPath());
  const auto size = fs::file_size(DbPath());
  ASSERT_TRUE(ReadStore(DbPath(), ""));
  EXPECT_EQ(fs::last_write_time(DbPath()), before);
  EXPECT_EQ(fs::file_size(DbPath()), size);
}

}  // namespace
}  // namespace vt::daemon::report
