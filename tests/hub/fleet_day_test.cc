// The fleet end to end over a day (issue #23, "Must show"): three units on the virtual clock, each
// with a day of sessions (one every two hours, a different patient and seed each), their
// vtherapist-uplinks, the shipped Mosquitto, one vtherapist-hub and PostgreSQL, all real. After
// the uplinks have drained, each unit's repetitions are all in PostgreSQL and equal to its
// SQLite rows: per unit, as many Observations as repetitions, each the resource the unit's row
// makes (daemon/fleet), value for value; and the unit's sessions and exercises are there by id.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "daemon/fleet/fhir_resources.h"
#include "daemon/store/session_store.h"
#include "test_postgres.h"
#include "test_programs.h"
#include "test_support.h"
#include "test_unit.h"
#include "uplink/test_broker.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kDatabase[] = "vtherapist";
// A day on the virtual clock: a session every two hours.
constexpr int kSessionsPerDay = 12;
constexpr double kSessionSpacingS = 7200;

// What a unit's SQLite says the hub must hold: resource id -> the resource its rows make, for
// every repetition (Observation), and the ids of its exercises and ended sessions.
struct UnitRows {
  std::map<std::string, json> observations;
  std::vector<std::string> other_ids;
};

UnitRows ReadUnitRows(const test::TestUnit& unit, const std::string& db) {
  UnitRows out;
  auto store = SessionStore::OpenReadOnly(db);
  if (!store) {
    ADD_FAILURE() << store.error().Message();
    return out;
  }
  const fleet::FleetIdentity identity = unit.Identity();
  // Each list held in a variable: value() is a reference into the Result.
  const std::vector<StoredSession> sessions = store->Sessions().value();
  for (const StoredSession& session : sessions) {
    if (session.end) out.other_ids.push_back(fleet::EncounterId(identity, session));
    const std::vector<Stored<ExerciseRecord>> exercises = store->Exercises(session.id).value();
    for (const Stored<ExerciseRecord>& exercise : exercises) {
      out.other_ids.push_back(fleet::ServiceRequestId(identity, session, exercise.record.index));
      const std::vector<Stored<RepetitionRecord>> repetitions =
          store->Repetitions(exercise.id).value();
      for (const auto& repetition : repetitions) {
        json resource = fleet::ObservationResource(identity, session, exercise, repetition);
        const std::string id = resource.at("id").get<std::string>();
        out.observations[id] = std::move(resource);
      }
    }
  }
  return out;
}

class FleetDay : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::FleetServersInstalled()) GTEST_SKIP() << test::kFleetServersNeeded;
    dir_ = test::TempDir("fleet_day");
    ASSERT_TRUE(broker_.Prepare(dir_));
    ASSERT_TRUE(broker_.AddUnit("unit-c"));
    ASSERT_TRUE(broker_.Start());
    ASSERT_TRUE(postgres_.Start(dir_));
    ASSERT_TRUE(postgres_.CreateDatabase(kDatabase));
    hub_ = std::make_unique<test::HubProgram>(broker_, postgres_.Uri(kDatabase), "hub-1");
    ASSERT_TRUE(hub_->Start());
  }
  void TearDown() override {
    uplinks_.clear();
    if (hub_) hub_->End(SIGTERM);
    hub_.reset();
    postgres_.Stop();
    broker_.Stop();
    std::error_code ignored;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ignored);
  }

  fs::path dir_;
  test::TestBroker broker_;
  test::TestPostgres postgres_;
  std::unique_ptr<test::HubProgram> hub_;
  std::vector<std::unique_ptr<test::UplinkProgram>> uplinks_;
};

TEST_F(FleetDay, ThreeUnitsDayOfSessionsReachPostgresqlEqualToTheirSqliteRows) {
  std::vector<test::TestUnit> units(3);
  const char* profiles[] = {"healthy", "bent-elbow", "limited-rom"};
  for (size_t i = 0; i < units.size(); ++i) {
    test::TestUnit& unit = units[i];
    unit.unit = std::string("unit-") + static_cast<char>('a' + i);
    unit.patient = "p-" + std::to_string(i + 1);
    unit.patient_profile = profiles[i];
    unit.seed = static_cast<int>(11 + i);
    unit.sessions = kSessionsPerDay;
    unit.session_spacing_s = kSessionSpacingS;
    unit.broker_port = broker_.port();
    unit.ca_file = broker_.Ca();
    unit.cert_file = broker_.Cert(unit.unit);
    unit.key_file = broker_.Key(unit.unit);
  }
  const auto db = [&](const test::TestUnit& unit) { return (dir_ / (unit.unit + ".db")).string(); };
  // The three days side by side, as three units would live them.
  const double day_start = test::SteadySeconds();
  {
    std::vector<std::thread> days;
    for (const test::TestUnit& unit : units) {
      days.emplace_back([&, unit] { EXPECT_TRUE(unit.Run(dir_ / unit.unit, db(unit))); });
    }
    for (std::thread& day : days) day.join();
  }
  const double day_s = test::SteadySeconds() - day_start;
  ASSERT_FALSE(HasFailure());

  const double drain_start = test::SteadySeconds();
  for (const test::TestUnit& unit : units) {
    uplinks_.push_back(std::make_unique<test::UplinkProgram>(
        dir_ / unit.unit / "vtherapist.toml", db(unit), dir_ / (unit.unit + "-uplink.log")));
    uplinks_.back()->Start(/*exit_when_empty=*/true);
  }
  for (auto& uplink : uplinks_) {
    int status = 0;
    ASSERT_TRUE(test::WaitFor([&] { return uplink->Exited(&status); }, 90)) << uplink->Log();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << uplink->Log();
  }
  const double drain_s = test::SteadySeconds() - drain_start;

  for (const test::TestUnit& unit : units) {
    SCOPED_TRACE(unit.unit);
    const UnitRows rows = ReadUnitRows(unit, db(unit));
    // A day of the program's 7 repetitions per session (test_unit.h).
    EXPECT_EQ(rows.observations.size(), static_cast<size_t>(7 * kSessionsPerDay));
    const std::string where = " WHERE site = '" + unit.site + "' AND unit = '" + unit.unit + "'";
    const json at_hub = json::parse(postgres_.Query(
        kDatabase, "SELECT coalesce(json_object_agg(id, resource), '{}') FROM resources" + where +
                       " AND resource_type = 'Observation'"));
    ASSERT_EQ(at_hub.size(), rows.observations.size());
    for (const auto& [id, expected] : rows.observations) {
      ASSERT_TRUE(at_hub.contains(id)) << id << " is not at the hub";
      EXPECT_EQ(at_hub.at(id), expected) << id;
    }
    const json other = json::parse(postgres_.Query(
        kDatabase, "SELECT coalesce(json_agg(id ORDER BY id), '[]') FROM resources" + where +
                       " AND resource_type <> 'Observation'"));
    std::vector<std::string> expected_other = rows.other_ids;
    std::sort(expected_other.begin(), expected_other.end());
    EXPECT_EQ(other.get<std::vector<std::string>>(), expected_other);
    EXPECT_EQ(expected_other.size(), static_cast<size_t>(3 * kSessionsPerDay));
  }
  EXPECT_EQ(postgres_.Count(kDatabase, "SELECT count(*) FROM rejected_messages"), 0);
  std::printf("  3 units x %d sessions: the days took %.1f s side by side, the drain %.1f s\n",
              kSessionsPerDay, day_s, drain_s);
}

}  // namespace
}  // namespace vt::daemon
