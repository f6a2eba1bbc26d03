// The fleet's faults end to end (issue #23, "Faults"), with every real program: a unit's session
// database written by vtherapistd on the virtual clock (test_unit.h), its vtherapist-uplink, the
// shipped Mosquitto (test_broker.h), vtherapist-hub and PostgreSQL (test_postgres.h). After each
// fault the hub's database holds exactly the unit's resources: as many as the unit stored, with the
// same ids, each once (nothing lost, nothing doubled), and the unit's outbox is empty.
//  - the broker killed (SIGKILL) while the uplink publishes, and started again;
//  - the uplink killed with SIGKILL 20 times at seeded random moments while it drains a large
//    outbox;
//  - the broker down for a simulated day while the unit works (the outbox grows on the virtual
//    clock), then back;
//  - outbox rows damaged so the hub refuses them: one it cannot read an id in, one whose message
//    names another id; each leaves the outbox by the digest of what the unit sent.
// tests/hub/hub_test.cc has the hub's own faults (killed mid-transaction and mid-stream, the
// database away, duplicate deliveries, two hubs).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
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
using test::WaitFor;

constexpr char kDatabase[] = "vtherapist";

class FleetFault : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::FleetServersInstalled()) GTEST_SKIP() << test::kFleetServersNeeded;
    // One folder, made anew for each test: PostgreSQL's socket path in it must stay short.
    dir_ = test::TempDir("fleet_fault");
    ASSERT_TRUE(broker_.Prepare(dir_));
    ASSERT_TRUE(broker_.Start());
    ASSERT_TRUE(postgres_.Start(dir_));
    ASSERT_TRUE(postgres_.CreateDatabase(kDatabase));
    hub_ = std::make_unique<test::HubProgram>(broker_, postgres_.Uri(kDatabase), "hub-1");
    ASSERT_TRUE(hub_->Start());
    unit_.broker_port = broker_.port();
    unit_.ca_file = broker_.Ca();
    unit_.cert_file = broker_.Cert(unit_.unit);
    unit_.key_file = broker_.Key(unit_.unit);
    // After a fault the uplink offers again, within seconds, what the hub has not confirmed.
    unit_.receipt_wait_s = 2;
  }
  void TearDown() override {
    uplink_.reset();
    if (hub_) {
      hub_->End(SIGTERM);
      std::string log = hub_->Log();
      // "vtherapist-hub: stopping; N received, N stored, N duplicates, ...": at-least-once made
      // visible.
      const size_t stopping = log.rfind("stopping; ");
      if (stopping != std::string::npos) {
        std::printf("  hub: %s", log.substr(stopping + 10).c_str());
      }
    }
    hub_.reset();
    postgres_.Stop();
    broker_.Stop();
    std::error_code ignored;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ignored);
  }

  // Writes the unit's sessions (vtherapistd on the virtual clock) into db_.
  void RunUnit() { ASSERT_TRUE(unit_.Run(dir_ / "unit", Db())); }
  std::string Db() const { return (dir_ / "sessions.db").string(); }
  // Overwrites the outbox row of `resource_id` with `payload` (no single quote in it), through
  // the sqlite3 shell: the damage a unit's store could hold.
  void OverwriteOutboxPayload(const std::string& resource_id, const std::string& payload) {
    const std::string sql =
        "UPDATE outbox SET payload = '" + payload + "' WHERE resource_id = '" + resource_id + "'";
    std::ofstream(dir_ / "damage.sql") << sql << ";\n";
    ASSERT_EQ(
        std::system(("sqlite3 '" + Db() + "' <'" + (dir_ / "damage.sql").string() + "'").c_str()),
        0)
        << sql;
  }
  // Starts the uplink to drain the outbox and exit; expects exactly `expected` at the hub and a
  // clean exit.
  void DrainAndExit(const std::vector<std::string>& expected) {
    Uplink().Start(/*exit_when_empty=*/true);
    ExpectExactlyTheUnitsResources(expected, 60);
    int status = 0;
    EXPECT_TRUE(WaitFor([&] { return Uplink().Exited(&status); }, 10)) << Uplink().Log();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Uplink().Log();
  }
  // DrainAndExit for every resource but the damaged row `damaged_id`, which the uplink says the
  // hub refused, `why` ("(it could not read its id)").
  void DrainAllButTheRefusedRow(const std::string& damaged_id, const std::string& why) {
    std::vector<std::string> expected = UnitResourceIds();
    expected.erase(std::find(expected.begin(), expected.end(), damaged_id));
    DrainAndExit(expected);
    EXPECT_NE(Uplink().Log().find("the hub refused " + damaged_id + " " + why), std::string::npos)
        << Uplink().Log();
  }
  test::UplinkProgram& Uplink() {
    if (!uplink_) {
      uplink_ = std::make_unique<test::UplinkProgram>(dir_ / "unit" / "vtherapist.toml", Db(),
                                                      dir_ / "uplink.log");
    }
    return *uplink_;
  }

  // The ids of every resource the unit's records make, sorted: each ended session's Encounter,
  // each exercise's ServiceRequest, each repetition's Observation (daemon/fleet's ids).
  std::vector<std::string> UnitResourceIds(int64_t* repetitions = nullptr) {
    std::vector<std::string> ids;
    auto store = SessionStore::OpenReadOnly(Db());
    if (!store) {
      ADD_FAILURE() << store.error().Message();
      return ids;
    }
    const fleet::FleetIdentity identity = unit_.Identity();
    int64_t count = 0;
    const std::vector<StoredSession> sessions = store->Sessions().value();
    for (const StoredSession& session : sessions) {
      if (session.end) ids.push_back(fleet::EncounterId(identity, session));
      const std::vector<Stored<ExerciseRecord>> exercises = store->Exercises(session.id).value();
      for (const Stored<ExerciseRecord>& exercise : exercises) {
        ids.push_back(fleet::ServiceRequestId(identity, session, exercise.record.index));
        const std::vector<Stored<RepetitionRecord>> performed =
            store->Repetitions(exercise.id).value();
        for (const auto& repetition : performed) {
          ids.push_back(fleet::ObservationId(identity, session, exercise.record.index,
                                             repetition.record.index));
          ++count;
        }
      }
    }
    if (repetitions != nullptr) *repetitions = count;
    std::sort(ids.begin(), ids.end());
    return ids;
  }
  // The ids of the unit's resources in the hub's database, sorted.
  std::vector<std::string> HubResourceIds() {
    std::vector<std::string> ids;
    const std::string list = postgres_.Query(
        kDatabase,
        "SELECT string_agg(id, ',' ORDER BY id) FROM resources WHERE unit = '" + unit_.unit + "'");
    for (size_t at = 0; at < list.size();) {
      size_t comma = list.find(',', at);
      if (comma == std::string::npos) comma = list.size();
      ids.push_back(list.substr(at, comma - at));
      at = comma + 1;
    }
    return ids;
  }
  long long HubCount() {
    return postgres_.Count(kDatabase,
                           "SELECT count(*) FROM resources WHERE unit = '" + unit_.unit + "'");
  }
  // The same on a connection held open, for polling every millisecond.
  long long HubCount(test::TestPostgres::Connection* connection) {
    return std::atoll(
        connection->Value("SELECT count(*) FROM resources WHERE unit = '" + unit_.unit + "'")
            .c_str());
  }
  int64_t Pending() {
    auto store = SessionStore::OpenReadOnly(Db());
    return store ? store->Outbox().value().pending : -1;
  }

  // How many times the hub has subscribed to the results so far (its log's "subscribed to").
  size_t HubSubscriptions() {
    const std::string log = hub_->Log();
    size_t count = 0;
    for (size_t at = log.find("subscribed to"); at != std::string::npos;
         at = log.find("subscribed to", at + 1)) {
      ++count;
    }
    return count;
  }

  // Starts the stopped broker again while the uplink is held (SIGSTOP), and lets the uplink go on
  // once the hub has subscribed again. Mosquitto 2.0.11 restores a session's plain subscriptions
  // from its persistence but not its shared ones (the hubs' $share/...), so what a unit publishes
  // after a restart and before a hub subscribes again is dropped at the broker and comes back as
  // probes (config/mosquitto/README.md; WhatTheBrokerDroppedBeforeTheHubSubscribedAgain... tests
  // that gap): a race between the two clients' backoffs that these tests are not about (in one CI
  // run, before probes were chained, the hub came back 50 s after the uplink and the last 38 rows
  // were still waiting when the wait ended). False (with the reason reported) when the broker did
  // not start or the hub did not subscribe; `back_s`, when the broker was back.
  bool StartTheBrokerHoldingTheUplink(double* back_s = nullptr) {
    const size_t before = HubSubscriptions();
    EXPECT_EQ(kill(Uplink().pid(), SIGSTOP), 0);
    const bool started = broker_.Start();
    EXPECT_TRUE(started);
    if (back_s != nullptr) *back_s = test::SteadySeconds();
    // The hub's next try may be 30 s away after a long outage (its reconnect_max_s).
    const bool resubscribed = started && WaitFor([&] { return HubSubscriptions() > before; }, 90);
    EXPECT_EQ(kill(Uplink().pid(), SIGCONT), 0);
    EXPECT_TRUE(resubscribed) << hub_->Log();
    return started && resubscribed;
  }

  // Waits until the hub holds `count` of the unit's resources and a moment more, then checks
  // that they are exactly `expected` and that the unit's outbox is empty.
  void ExpectExactlyTheUnitsResources(const std::vector<std::string>& expected, double seconds) {
    const long long count = static_cast<long long>(expected.size());
    EXPECT_TRUE(WaitFor([&] { return HubCount() >= count && Pending() == 0; }, seconds))
        << HubCount() << " of " << count << " at the hub, " << Pending() << " pending\n"
        << Uplink().Log() << hub_->Log();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // nothing more comes
    const std::vector<std::string> at_hub = HubResourceIds();
    EXPECT_EQ(at_hub.size(), expected.size());
    EXPECT_EQ(at_hub, expected);
    EXPECT_EQ(Pending(), 0);
  }

  fs::path dir_;
  test::TestBroker broker_;
  test::TestPostgres postgres_;
  std::unique_ptr<test::HubProgram> hub_;
  std::unique_ptr<test::UplinkProgram> uplink_;
  test::TestUnit unit_;
};

TEST_F(FleetFault, TheBrokerKilledMidPublishAndStartedAgainLosesAndDoublesNothing) {
  unit_.sessions = 60;
  RunUnit();
  int64_t repetitions = 0;
  const std::vector<std::string> expected = UnitResourceIds(&repetitions);
  ASSERT_GT(repetitions, 300);
  ASSERT_EQ(Pending(), static_cast<int64_t>(expected.size()));

  Uplink().Start();
  ASSERT_TRUE(
      WaitFor([&] { return HubCount() >= static_cast<long long>(expected.size()) / 4; }, 30))
      << Uplink().Log();
  broker_.Kill();
  const long long at_kill = HubCount();
  EXPECT_LT(at_kill, static_cast<long long>(expected.size()))
      << "the broker was not killed mid-publish; make the outbox larger";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(StartTheBrokerHoldingTheUplink());
  // The uplink's next try may be seconds away (its backoff grew while the broker was down).
  ExpectExactlyTheUnitsResources(expected, 90);
  // "stopping; N published (N offered again), ...": what the broker had acknowledged and lost,
  // offered again.
  Uplink().End(SIGTERM);
  const std::string log = Uplink().Log();
  const size_t stopping = log.rfind("stopping; ");
  std::printf("  %zu resources, %lld at the hub when the broker was killed; uplink: %s",
              expected.size(), at_kill,
              stopping == std::string::npos ? "\n" : log.substr(stopping + 10).c_str());
}

TEST_F(FleetFault, WhatTheBrokerDroppedBeforeTheHubSubscribedAgainComesAtTheHubsPace) {
  // The gap StartTheBrokerHoldingTheUplink keeps the other tests out of: after a broker restart
  // the uplink is back before the hub (held here), so everything it sends is dropped at the
  // broker (Mosquitto does not restore the hub's shared subscription). Offered again one probe
  // per receipt_wait_s (2 s), the 600 rows would take 20 minutes; once a probe is answered the
  // next goes at once, so they come as fast as the hub answers.
  unit_.sessions = 60;
  RunUnit();
  const std::vector<std::string> expected = UnitResourceIds();
  ASSERT_EQ(Pending(), static_cast<int64_t>(expected.size()));
  broker_.Stop();
  ASSERT_EQ(kill(hub_->pid(), SIGSTOP), 0);
  const size_t subscriptions = HubSubscriptions();
  ASSERT_TRUE(broker_.Start());
  Uplink().Start();
  // Until the broker has acknowledged every row (the uplink then waits for receipts).
  const bool dropped = WaitFor(
      [&] { return Uplink().Log().find("no receipt from the hub") != std::string::npos; }, 30);
  ASSERT_EQ(kill(hub_->pid(), SIGCONT), 0);
  ASSERT_TRUE(dropped) << Uplink().Log();
  ASSERT_TRUE(WaitFor([&] { return HubSubscriptions() > subscriptions; }, 60)) << hub_->Log();
  const double back = test::SteadySeconds();
  ExpectExactlyTheUnitsResources(expected, 60);
  std::printf(
      "  %zu resources sent while the hub was away, at the hub %.1f s after it subscribed\n",
      expected.size(), test::SteadySeconds() - back);
}

TEST_F(FleetFault, TheUplinkKilledTwentyTimesWhileDrainingLosesAndDoublesNothing) {
  unit_.sessions = 80;
  RunUnit();
  const std::vector<std::string> expected = UnitResourceIds();
  const auto total = static_cast<long long>(expected.size());
  ASSERT_EQ(Pending(), total);

  // Each life of the uplink is killed while it drains: once it has brought 5..25 new resources to
  // the hub (after resending what it cannot know was received), and 0..3 ms later, so the kill
  // falls anywhere in its turn (publishing, reading acknowledgements and receipts, deleting
  // rows). Seeded, so that a failure comes back the same.
  std::mt19937 random(23);
  std::uniform_int_distribution<int> rows_per_life(5, 25);
  std::uniform_int_distribution<int> delay_us(0, 3000);
  test::TestPostgres::Connection poll(postgres_.Conninfo(kDatabase));
  std::vector<long long> at_hub_at_kill;
  for (int kill = 0; kill < 20; ++kill) {
    const long long target = std::min(HubCount(&poll) + rows_per_life(random), total - 1);
    Uplink().Start();
    int status = 0;
    const double end = test::SteadySeconds() + 30;
    while (HubCount(&poll) < target && !Uplink().Exited(&status)) {
      ASSERT_LT(test::SteadySeconds(), end) << Uplink().Log();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(random)));
    status = Uplink().End(SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the uplink had exited before kill " << kill + 1 << "\n"
        << Uplink().Log();
    at_hub_at_kill.push_back(HubCount(&poll));
  }
  EXPECT_LT(at_hub_at_kill.back(), total) << "the outbox drained before the 20th kill";
  const int64_t pending_after = Pending();
  DrainAndExit(expected);
  std::printf("  %zu resources; at the hub at each kill:", expected.size());
  for (long long count : at_hub_at_kill) std::printf(" %lld", count);
  std::printf("; %lld still in the outbox after the 20th\n", static_cast<long long>(pending_after));
}

TEST_F(FleetFault, AnOutboxRowWhoseIdCannotBeReadIsQuarantinedAndLeavesTheOutbox) {
  // A row the hub can never read (a damaged payload: not even JSON), among good ones. The hub
  // keeps it in its quarantine and answers "unreadable <digest>"; the uplink lets it go and
  // drains the rest, instead of offering it on every probe for ever.
  RunUnit();
  const std::string damaged = "{\"resourceType\": \"Observation\", \"id\": \"obs-";
  std::string damaged_id;
  {
    auto store = SessionStore::OpenReadOnly(Db());
    ASSERT_TRUE(store) << store.error().Message();
    const std::vector<OutboxRow> rows = store->OutboxAfter(0, 1000).value();
    for (const OutboxRow& row : rows) {
      if (row.entry.resource_type == "Observation") {
        damaged_id = row.entry.resource_id;
        break;
      }
    }
  }
  ASSERT_FALSE(damaged_id.empty());
  ASSERT_NO_FATAL_FAILURE(OverwriteOutboxPayload(damaged_id, damaged));
  DrainAllButTheRefusedRow(damaged_id, "(it could not read its id)");
  // Kept whole at the hub, once, with no id and its reason.
  EXPECT_EQ(postgres_.Query(kDatabase,
                            "SELECT convert_from(payload, 'UTF8') FROM rejected_messages WHERE "
                            "resource_id IS NULL AND reason LIKE '%unit-a/results: not JSON%'"),
            damaged);
  EXPECT_EQ(postgres_.Count(kDatabase, "SELECT count(*) FROM rejected_messages"), 1);
}

TEST_F(FleetFault, AnOutboxRowWhoseMessageNamesAnotherIdIsQuarantinedAndLeavesTheOutbox) {
  // A row whose payload was damaged into a message that still has a readable id, but not the
  // row's (one hex digit changed), and that the hub refuses (no subject). "rejected <that id>"
  // finds no row at the unit; the "rejected-message <digest>" that follows it does (the digest of
  // what the unit sent), so the uplink lets the row go and drains the rest. Without it the row
  // would be offered on every probe for ever and the uplink would never find its outbox empty.
  RunUnit();
  std::string damaged_id;
  std::string other_id;
  std::string damaged;
  {
    auto store = SessionStore::OpenReadOnly(Db());
    ASSERT_TRUE(store) << store.error().Message();
    const std::vector<OutboxRow> rows = store->OutboxAfter(0, 1000).value();
    for (const OutboxRow& row : rows) {
      if (row.entry.resource_type != "Observation") continue;
      damaged_id = row.entry.resource_id;
      nlohmann::json resource = nlohmann::json::parse(row.entry.payload);
      other_id = damaged_id;
      other_id.back() = other_id.back() == '0' ? '1' : '0';
      resource["id"] = other_id;
      resource.erase("subject");
      damaged = resource.dump();
      break;
    }
  }
  ASSERT_FALSE(damaged_id.empty());
  // The payload as an SQL literal (a JSON dump holds no single quote, but be sure).
  ASSERT_EQ(damaged.find('\''), std::string::npos);
  ASSERT_NO_FATAL_FAILURE(OverwriteOutboxPayload(damaged_id, damaged));
  DrainAllButTheRefusedRow(damaged_id, "(the message it got named another id)");
  // Kept whole at the hub, once, under the id it carried, with its reason.
  EXPECT_EQ(postgres_.Query(kDatabase,
                            "SELECT convert_from(payload, 'UTF8') FROM rejected_messages WHERE "
                            "resource_id = '" +
                                other_id + "' AND reason LIKE '%subject%'"),
            damaged);
  EXPECT_EQ(postgres_.Count(kDatabase, "SELECT count(*) FROM rejected_messages"), 1);
}

TEST_F(FleetFault, TheBrokerDownForASimulatedDayLosesAndDoublesNothing) {
  // The unit's uplink runs all along: connected first, then the broker goes down for the unit's
  // whole day (a session every 20 minutes of the virtual clock, 24 hours of it), then it is back.
  unit_.sessions = 72;
  unit_.session_spacing_s = 1200;
  unit_.WriteConfig(dir_ / "unit");
  {
    auto made = SessionStore::Open(Db());  // the database the service makes at its first start
    ASSERT_TRUE(made) << made.error().Message();
  }
  Uplink().Start();
  ASSERT_TRUE(WaitFor([&] { return Uplink().Log().find("connected to") != std::string::npos; }, 15))
      << Uplink().Log();
  broker_.Stop();
  const double day_start = test::SteadySeconds();
  RunUnit();
  const double day_s = test::SteadySeconds() - day_start;
  int64_t repetitions = 0;
  const std::vector<std::string> expected = UnitResourceIds(&repetitions);
  ASSERT_GT(repetitions, 400);
  EXPECT_EQ(Pending(), static_cast<int64_t>(expected.size())) << "sent while the broker was down";
  EXPECT_EQ(HubCount(), 0);

  double back = 0;
  ASSERT_TRUE(StartTheBrokerHoldingTheUplink(&back));
  // The uplink's next try may be up to 60 s away (PublisherOptions::reconnect_max_s); the drain
  // itself takes 6 s on an idle machine and several times that beside other fleet tests.
  ExpectExactlyTheUnitsResources(expected, 150);
  std::printf(
      "  %zu resources (%lld repetitions) from a day offline: the day took %.1f s, the "
      "drain %.1f s after the broker was back (the uplink's backoff included)\n",
      expected.size(), static_cast<long long>(repetitions), day_s,
      test::SteadySeconds() - back - 0.5);
}

}  // namespace
}  // namespace vt::daemon
