// `vtherapist report --db postgresql://...` (issue #23): real units (vtherapistd on the virtual
// clock, test_unit.h) whose outboxes go through the hub's checks and its database writer into a
// real PostgreSQL (test_postgres.h); the report read from there is the units' own report (the
// same JSON, but for the fields that name the database and the patient's pseudonym), across units
// and patients; and the program says clearly why it cannot read a database.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/fleet/fhir_outbox_encoder.h"
#include "daemon/hub/resource_database.h"
#include "daemon/hub/result_message.h"
#include "daemon/report/hub_reader.h"
#include "daemon/report/report_json.h"
#include "daemon/report/store_reader.h"
#include "test_postgres.h"
#include "test_support.h"
#include "test_unit.h"

namespace vt::daemon::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One PostgreSQL for the suite (initdb takes seconds); each test has a database of its own.
class HubReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::system("test -x \"$(pg_config --bindir 2>/dev/null || echo "
                    "/usr/lib/postgresql/15/bin)/initdb\"") != 0) {
      return;
    }
    suite_dir_ = new fs::path(vt::test::TempDir("hub_report"));
    postgres_ = new vt::test::TestPostgres();
    if (!postgres_->Start(*suite_dir_)) {
      delete postgres_;
      postgres_ = nullptr;
    }
  }
  static void TearDownTestSuite() {
    delete postgres_;
    postgres_ = nullptr;
    if (suite_dir_ != nullptr) {
      std::error_code ignored;
      fs::remove_all(*suite_dir_, ignored);
      delete suite_dir_;
      suite_dir_ = nullptr;
    }
  }
  void SetUp() override {
    if (postgres_ == nullptr)
      GTEST_SKIP() << "PostgreSQL's server is needed (scripts/install-deps)";
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = *suite_dir_ / name;
    fs::create_directories(dir_);
    database_ = "report_" + std::to_string(++databases_);
    ASSERT_TRUE(postgres_->CreateDatabase(database_));
    auto made = hub::ResourceDatabase::Open(postgres_->Conninfo(database_));  // the hub's schema
    ASSERT_TRUE(made) << made.error().Message();
    writer_.emplace(std::move(*made));
  }

  // What the hub does with each of `unit`'s outbox rows: the checks, then the database writer.
  void Ingest(const vt::test::TestUnit& unit, const std::string& db) {
    for (const OutboxRow& row : vt::test::OutboxRows(db)) {
      auto message = hub::ParseResultMessage(unit.Topic(), row.entry.payload);
      ASSERT_TRUE(message) << message.error().Message();
      auto stored = writer_->Store(*message, "test-hub");
      ASSERT_TRUE(stored) << stored.error().Message();
      ASSERT_EQ(*stored, hub::StoreOutcome::kStored) << row.entry.resource_id;
    }
  }
  std::string Uri() const { return postgres_->Uri(database_); }

  // The report of the hub's database, as JSON.
  json HubJson(const std::string& patient = "") {
    auto database = HubDatabase::Connect(Uri());
    if (!database) {
      ADD_FAILURE() << database.error().Message();
      return {};
    }
    auto report = database->Read(patient);
    if (!report) {
      ADD_FAILURE() << report.error().Message();
      return {};
    }
    EXPECT_EQ(report->unplaced, 0);
    return ReportJson(report->data);
  }

  fs::path dir_;
  std::string database_;
  std::optional<hub::ResourceDatabase> writer_;
  static inline fs::path* suite_dir_ = nullptr;
  static inline vt::test::TestPostgres* postgres_ = nullptr;
  static inline int databases_ = 0;
};

json UnitJson(const std::string& db, const std::string& patient = "") {
  auto data = ReadStore(db, patient);
  if (!data) {
    ADD_FAILURE() << data.error().Message();
    return {};
  }
  return ReportJson(*data);
}

// `unit_report` as the hub tells it: the database and its schema are the hub's, each session
// names its site and unit, and its patient by the pseudonym.
json AsAtTheHub(json unit_report, const vt::test::TestUnit& unit, const json& hub_report) {
  unit_report["database"] = hub_report["database"];
  unit_report["schema_version"] = hub_report["schema_version"];
  if (unit_report["patient"].is_string()) {
    unit_report["patient"] =
        fleet::PatientPseudonym(unit.Identity(), unit_report["patient"].get<std::string>());
  }
  for (json& session : unit_report["sessions"]) {
    session["patient_id"] =
        fleet::PatientPseudonym(unit.Identity(), session["patient_id"].get<std::string>());
    session["site"] = unit.site;
    session["unit"] = unit.unit;
  }
  return unit_report;
}

// The sessions of `report` that `unit` recorded.
json SessionsOf(const json& report, const std::string& unit) {
  json out = json::array();
  for (const json& session : report["sessions"]) {
    if (session["unit"] == unit) out.push_back(session);
  }
  return out;
}

int Repetitions(const json& report) { return report["summary"]["repetitions_done"].get<int>(); }

TEST_F(HubReport, IsTheUnitsOwnReportForOneUnitWithTwoPatients) {
  vt::test::TestUnit unit;
  unit.sessions = 2;
  const std::string db = (dir_ / "unit-a.db").string();
  ASSERT_TRUE(unit.Run(dir_ / "p-1", db));
  unit.patient = "p-2";
  unit.patient_profile = "bent-elbow";
  unit.seed = 2;
  ASSERT_TRUE(unit.Run(dir_ / "p-2", db));
  Ingest(unit, db);

  const json hub = HubJson();
  const json own = UnitJson(db);
  ASSERT_EQ(own["sessions"].size(), 4u);
  ASSERT_GT(Repetitions(own), 20);
  EXPECT_EQ(hub, AsAtTheHub(own, unit, hub)) << json::diff(AsAtTheHub(own, unit, hub), hub).dump(1);
  // What the comparison leans on is really there: checks, warnings, adaptation, events.
  int checks = 0, adaptation = 0, events = 0;
  for (const json& session : hub["sessions"]) {
    events += static_cast<int>(session["events"].size());
    for (const json& exercise : session["exercises"]) {
      for (const json& repetition : exercise["repetitions"]) {
        checks += static_cast<int>(repetition["checks"].size());
        adaptation += static_cast<int>(repetition["adaptation"].size());
      }
    }
  }
  EXPECT_GT(checks, 0);
  EXPECT_GT(adaptation, 0);
  EXPECT_GT(events, 8);
  EXPECT_EQ(hub["database"], Uri());
  EXPECT_EQ(hub["schema_version"], 1);

  // One patient: the hub knows the patient by the pseudonym only.
  const std::string pseudonym = fleet::PatientPseudonym(unit.Identity(), "p-2");
  const json one = HubJson(pseudonym);
  EXPECT_EQ(one["sessions"].size(), 2u);
  EXPECT_EQ(one, AsAtTheHub(UnitJson(db, "p-2"), unit, one));
  EXPECT_EQ(one.dump().find("\"p-2\""), std::string::npos);
}

TEST_F(HubReport, ReportsAcrossUnitsAndKnowsAPatientWhoMovedAsOne) {
  vt::test::TestUnit a;
  a.sessions = 2;
  vt::test::TestUnit b;
  b.unit = "unit-b";
  b.sessions = 1;
  b.seed = 7;
  b.patient_profile = "slow";
  const std::string db_a = (dir_ / "unit-a.db").string(), db_b = (dir_ / "unit-b.db").string();
  ASSERT_TRUE(a.Run(dir_ / "unit-a", db_a));
  ASSERT_TRUE(b.Run(dir_ / "unit-b", db_b));  // the same patient p-1, at another unit
  vt::test::TestUnit b2 = b;
  b2.patient = "p-3";
  ASSERT_TRUE(b2.Run(dir_ / "unit-b-p3", db_b));
  Ingest(a, db_a);
  Ingest(b, db_b);

  const json hub = HubJson();
  const json own_a = AsAtTheHub(UnitJson(db_a), a, hub), own_b = AsAtTheHub(UnitJson(db_b), b, hub);
  ASSERT_EQ(hub["sessions"].size(), 4u);
  EXPECT_EQ(SessionsOf(hub, "unit-a"), own_a["sessions"]);
  EXPECT_EQ(SessionsOf(hub, "unit-b"), own_b["sessions"]);
  EXPECT_EQ(Repetitions(hub), Repetitions(own_a) + Repetitions(own_b));
  // The virtual clock starts every unit at the same wall-clock time: sessions of the two units
  // interleave by start, then by unit.
  for (size_t i = 1; i < hub["sessions"].size(); ++i) {
    const json& before = hub["sessions"][i - 1];
    const json& after = hub["sessions"][i];
    EXPECT_LE(before["started"].get<std::string>(), after["started"].get<std::string>());
  }
  // p-1 did sessions at both units: one pseudonym, one report.
  const std::string p1 = fleet::PatientPseudonym(a.Identity(), "p-1");
  const json moved = HubJson(p1);
  ASSERT_EQ(moved["sessions"].size(), 3u);
  EXPECT_EQ(SessionsOf(moved, "unit-a").size(), 2u);
  EXPECT_EQ(SessionsOf(moved, "unit-b").size(), 1u);
}

TEST_F(HubReport, ASessionStillGoingOnIsReportedFromItsPrescriptionsUntilItsEncounterComes) {
  // A store written in code, with the FHIR encoder the service sets: one session ended, one not.
  const vt::test::TestUnit unit;
  const std::string db = (dir_ / "unit-a.db").string();
  {
    auto store = SessionStore::Open(db);
    ASSERT_TRUE(store) << store.error().Message();
    store->SetOutboxEncoder(std::make_shared<fleet::FhirOutboxEncoder>(unit.Identity()));
    for (int s = 0; s < 2; ++s) {
      SessionRecord session{"p-1",
                            "Shoulder week 3",
                            "2024-05-0" + std::to_string(s + 1) + "T09:30:00+02:00",
                            ClockKind::kVirtual,
                            "/etc/vtherapist/vtherapist.toml",
                            50.0};
      const int64_t id = store->BeginSession(session).value();
      ExerciseRecord exercise;
      exercise.session_id = id;
      exercise.name = "Shoulder abduction (right)";
      exercise.prescription = {0.9, 2.0, 3.0, 1.0, 3};
      const int64_t exercise_id = store->BeginExercise(exercise).value();
      RepetitionRecord repetition;
      repetition.exercise_id = exercise_id;
      repetition.start_s = 55;
      repetition.end_s = 61.5;
      repetition.metrics.score = std::nan("");  // not measured
      ASSERT_TRUE(store->AddRepetition(repetition));
      ASSERT_TRUE(store->AddEvent({id, 51.0, "state", "idle -> countdown: start"}));
      if (s == 0) {
        ASSERT_TRUE(
            store->EndSession(id, {"2024-05-01T09:40:00+02:00", SessionStatus::kCompleted, "1"}));
      }
    }
  }
  Ingest(unit, db);
  const json hub = HubJson();
  json own = AsAtTheHub(UnitJson(db), unit, hub);
  ASSERT_EQ(hub["sessions"].size(), 2u);
  EXPECT_EQ(hub["sessions"][0], own["sessions"][0]);
  // The second is in progress: everything but its events, which come with its Encounter.
  EXPECT_EQ(hub["sessions"][1]["status"], "in progress");
  EXPECT_TRUE(hub["sessions"][1]["events"].empty());
  own["sessions"][1]["events"] = json::array();
  EXPECT_EQ(hub["sessions"][1], own["sessions"][1]);
  EXPECT_TRUE(hub["sessions"][1]["exercises"][0]["repetitions"][0]["metrics"]["score"].is_null());
}

TEST_F(HubReport, AnObservationWhoseServiceRequestHasNotArrivedIsCountedNotHidden) {
  const vt::test::TestUnit unit;
  const std::string db = (dir_ / "unit-a.db").string();
  ASSERT_TRUE(unit.Run(dir_ / "unit", db));
  int observations = 0;
  for (const OutboxRow& row : vt::test::OutboxRows(db)) {
    if (row.entry.resource_type == "ServiceRequest") continue;  // another hub's, still to commit
    observations += row.entry.resource_type == "Observation";
    auto message = hub::ParseResultMessage(unit.Topic(), row.entry.payload);
    ASSERT_TRUE(message);
    ASSERT_TRUE(writer_->Store(*message, "test-hub"));
  }
  ASSERT_GT(observations, 0);
  auto database = HubDatabase::Connect(Uri());
  ASSERT_TRUE(database) << database.error().Message();
  auto report = database->Read("");
  ASSERT_TRUE(report) << report.error().Message();
  EXPECT_EQ(report->unplaced, observations);
  ASSERT_EQ(report->data.sessions.size(), 1u);
  EXPECT_TRUE(report->data.sessions[0].exercises.empty());
}

TEST_F(HubReport, ADatabaseThatIsNotAHubsOrIsNewerIsRefusedByName) {
  ASSERT_TRUE(postgres_->CreateDatabase("empty"));
  auto empty = HubDatabase::Connect(postgres_->Uri("empty"));
  ASSERT_TRUE(empty) << empty.error().Message();
  auto read = empty->Read("");
  ASSERT_FALSE(read);
  EXPECT_EQ(read.error().file, postgres_->Uri("empty"));
  EXPECT_NE(read.error().reason.find("not a vtherapist hub's database"), std::string::npos)
      << read.error().Message();
  // The connection stays usable after a refused read: the same answer, not "transaction
  // aborted".
  auto again = empty->Read("");
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().reason, read.error().reason);

  postgres_->Query(database_, "UPDATE hub_schema SET version = 2");
  auto newer = HubDatabase::Connect(Uri());
  ASSERT_TRUE(newer);
  read = newer->Read("");
  ASSERT_FALSE(read);
  EXPECT_NE(read.error().reason.find("newer vtherapist-hub (schema 2"), std::string::npos)
      << read.error().Message();
}

TEST(HubUri, APasswordNeverAppearsInTheName) {
  EXPECT_TRUE(IsPostgresUri("postgresql://hub/vtherapist"));
  EXPECT_TRUE(IsPostgresUri("postgres://hub/vtherapist"));
  EXPECT_FALSE(IsPostgresUri("/var/lib/vtherapist/sessions.db"));
  EXPECT_FALSE(IsPostgresUri("postgresql.db"));
  EXPECT_EQ(UriWithoutPassword("postgresql://clinic:s3cret@hub:5432/vtherapist"),
            "postgresql://clinic@hub:5432/vtherapist");
  EXPECT_EQ(UriWithoutPassword("postgresql://hub/vt?user=clinic&password=s3cret&sslmode=require"),
            "postgresql://hub/vt?user=clinic&sslmode=require");
  EXPECT_EQ(UriWithoutPassword("postgresql://hub/vt?password=s3cret"), "postgresql://hub/vt");
  EXPECT_EQ(UriWithoutPassword("postgresql:///vt?host=/run/postgresql"),
            "postgresql:///vt?host=/run/postgresql");
  EXPECT_EQ(UriWithoutPassword("postgresql://a@b@hub/vt"), "postgresql://a@b@hub/vt");
}

// The program, end to end: `vtherapist report --db postgresql://...`.
struct CliRun {
  int status = -1;
  std::string out, err;
};
CliRun RunReport(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "cli.out", err = dir / "cli.err";
  const std::string command = vt::test::CliBinary() + " report " + args + " >'" + out.string() +
                              "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  auto read = [](const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
}

TEST_F(HubReport, TheProgramPrintsTheSameReportFromTheHubAsFromTheUnit) {
  vt::test::TestUnit unit;
  unit.sessions = 2;
  const std::string db = (dir_ / "unit-a.db").string();
  ASSERT_TRUE(unit.Run(dir_ / "unit", db));
  Ingest(unit, db);
  const CliRun hub = RunReport(dir_, "--db '" + Uri() + "' --json");
  ASSERT_EQ(hub.status, 0) << hub.err;
  const CliRun own = RunReport(dir_, "--db '" + db + "' --json");
  ASSERT_EQ(own.status, 0) << own.err;
  const json hub_report = json::parse(hub.out);
  EXPECT_EQ(hub_report, AsAtTheHub(json::parse(own.out), unit, hub_report));

  const CliRun html =
      RunReport(dir_, "--db '" + Uri() + "' --html '" + (dir_ / "report.html").string() + "'");
  ASSERT_EQ(html.status, 0) << html.err;
  std::ifstream page(dir_ / "report.html");
  std::stringstream text;
  text << page.rdbuf();
  EXPECT_NE(text.str().find("unit-a at site clinic"), std::string::npos);

  const CliRun nobody = RunReport(dir_, "--db '" + Uri() + "' --json --patient p-1");
  EXPECT_EQ(nobody.status, 65);
  EXPECT_NE(nobody.err.find("no session of patient \"p-1\" (patients: " +
                            fleet::PatientPseudonym(unit.Identity(), "p-1") + ")"),
            std::string::npos)
      << nobody.err;
}

TEST_F(HubReport, TheProgramSaysWhyItCannotReadADatabaseAndExitsNonZero) {
  // Not a URI libpq reads: a usage error.
  const CliRun bad = RunReport(dir_, "--db 'postgresql://hub/vt?colour=blue' --json");
  EXPECT_EQ(bad.status, 64) << bad.err;
  EXPECT_NE(bad.err.find("vtherapist: postgresql://hub/vt?colour=blue: not a PostgreSQL "
                         "connection URI"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.out, "");
  // Nothing listening there: the input cannot be opened; the password is never shown.
  const std::string nowhere = "postgresql://clinic:s3cret@/vt?host=" + (dir_ / "none").string();
  const CliRun unreachable = RunReport(dir_, "--db '" + nowhere + "' --json");
  EXPECT_EQ(unreachable.status, 66) << unreachable.err;
  EXPECT_NE(unreachable.err.find("vtherapist: postgresql://clinic@/vt?host=" +
                                 (dir_ / "none").string() + ": cannot connect: "),
            std::string::npos)
      << unreachable.err;
  EXPECT_EQ(unreachable.err.find("s3cret"), std::string::npos) << unreachable.err;
  EXPECT_EQ(std::count(unreachable.err.begin(), unreachable.err.end(), '\n'), 1)
      << "one line: " << unreachable.err;
  // A server there, but no such database.
  const CliRun missing = RunReport(dir_, "--db '" + postgres_->Uri("no_such_db") + "' --json");
  EXPECT_EQ(missing.status, 66) << missing.err;
  EXPECT_NE(missing.err.find("\"no_such_db\" does not exist"), std::string::npos) << missing.err;
  // A database that is not a hub's: its data cannot be read as a report.
  ASSERT_TRUE(postgres_->CreateDatabase("other"));
  const CliRun other = RunReport(dir_, "--db '" + postgres_->Uri("other") + "' --json");
  EXPECT_EQ(other.status, 65) << other.err;
  EXPECT_NE(other.err.find("not a vtherapist hub's database"), std::string::npos) << other.err;
}

}  // namespace
}  // namespace vt::daemon::report
