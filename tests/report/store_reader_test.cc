#include "daemon/report/store_reader.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "daemon/core/store_schema.h"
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
  ASSERT_EQ(second.checks.size(), 1u);
  EXPECT_TRUE(second.checks[0].violated);
  EXPECT_EQ(second.checks[0].reminder, "Keep your elbow straight");
  EXPECT_DOUBLE_EQ(second.checks[0].max_deviation_m, 0.09);
  EXPECT_EQ(exercise.repetitions[0].record.adaptation_log,
            "amplitude 0.9 -> 0.85: apex missed by 9 cm\nwait 3 -> 3.5: slow");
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

TEST_F(ReportStoreReader, RefusesViolationsOfTheWrongShape) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  Exec(DbPath(), "UPDATE repetitions SET violations = '{\"joint\": 1}' WHERE id = 2;");
  auto data = ReadStore(DbPath(), "");
  ASSERT_FALSE(data);
  EXPECT_NE(data.error().Message().find("repetition 2"), std::string::npos)
      << data.error().Message();
}

TEST_F(ReportStoreReader, LeavesTheDatabaseUnchanged) {
  ASSERT_TRUE(test::WriteSampleStore(DbPath()));
  const auto before = fs::last_write_time(DbPath());
  const auto size = fs::file_size(DbPath());
  ASSERT_TRUE(ReadStore(DbPath(), ""));
  EXPECT_EQ(fs::last_write_time(DbPath()), before);
  EXPECT_EQ(fs::file_size(DbPath()), size);
}

TEST(ReportParseViolations, ReadsWhatTheStoreWritesAndRefusesOtherShapes) {
  auto checks = ParseViolations(
      R"([{"joint":"ElbowRight","type":"plane","reference":"ShoulderRight",)"
      R"("max_deviation_m":0.07,"violated_s":0.8,"violated":true,"reminder":"Keep it in line"}])",
      "db");
  ASSERT_TRUE(checks);
  ASSERT_EQ(checks->size(), 1u);
  EXPECT_EQ((*checks)[0].type, "plane");
  EXPECT_DOUBLE_EQ((*checks)[0].violated_s, 0.8);
  EXPECT_TRUE(ParseViolations("[]", "db"));
  EXPECT_FALSE(ParseViolations("{}", "db"));
  EXPECT_FALSE(ParseViolations("[1]", "db"));
  EXPECT_FALSE(ParseViolations(R"([{"joint": 1}])", "db"));
  EXPECT_FALSE(ParseViolations("not json", "db"));
}

}  // namespace
}  // namespace vt::daemon::report
