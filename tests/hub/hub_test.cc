// The hub against a real Mosquitto (the shipped configuration, tests/uplink/test_broker.h) and a
// real PostgreSQL (test_postgres.h), both started here in a temporary directory: every message is
// stored once; a duplicate delivery is stored once; bad messages are rejected, counted, and the
// stream goes on; a database that goes away loses nothing; a hub killed mid-transaction or
// mid-stream and restarted loses nothing and doubles nothing; two hubs sharing the subscription
// split the stream and together store everything once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "daemon/hub/result_ingest.h"
#include "daemon/uplink/mqtt_client.h"
#include "daemon/uplink/receipt.h"
#include "fleet_resources.h"
#include "test_fhir_schema.h"
#include "test_postgres.h"
#include "test_programs.h"
#include "test_support.h"
#include "uplink/test_broker.h"

namespace vt::daemon::hub {
namespace {

namespace fs = std::filesystem;

constexpr char kDatabase[] = "vtherapist";

double Now() { return test::SteadySeconds(); }
using test::WaitFor;
std::string ReadText(const fs::path& path) { return test::ReadLog(path); }

// A unit as the broker sees it: its certificate, publishing on its topic with QoS 1, and
// subscribed to its receipts (daemon/uplink/receipt.h), which it keeps.
class UnitPublisher {
 public:
  bool Connect(const test::TestBroker& broker, const std::string& unit) {
    topic_ = "vtherapist/clinic/" + unit + "/results";
    uplink::MqttClient::Callbacks callbacks;
    callbacks.connected = [this](int code, std::string_view) { connected_ = code == 0; };
    callbacks.acknowledged = [this](int) { ++acknowledged_; };
    callbacks.subscribed = [this](int granted_qos) { subscribed_ = granted_qos <= 2; };
    callbacks.message = [this](std::string_view, std::string_view payload) {
      receipts.emplace_back(payload);
    };
    auto client = uplink::MqttClient::Create({"localhost", broker.port(), 30, "test-" + unit,
                                              broker.Ca(), broker.Cert(unit), broker.Key(unit)},
                                             std::move(callbacks));
    if (!client) {
      ADD_FAILURE() << client.error().Message();
      return false;
    }
    client_ = std::move(*client);
    if (auto connected = client_->Connect(); !connected) {
      ADD_FAILURE() << connected.error().Message();
      return false;
    }
    if (!Pump([&] { return connected_; })) return false;
    if (auto subscribing = client_->Subscribe(uplink::ReceiptsTopic("clinic", unit));
        !subscribing) {
      ADD_FAILURE() << subscribing.error().Message();
      return false;
    }
    return Pump([&] { return subscribed_; });
  }
  // Publishes every payload and waits until the broker has acknowledged them all.
  bool Publish(const std::vector<std::string>& payloads) {
    const int target = acknowledged_ + static_cast<int>(payloads.size());
    for (const std::string& payload : payloads) {
      if (auto mid = client_->Publish(topic_, payload); !mid) {
        ADD_FAILURE() << mid.error().Message();
        return false;
      }
    }
    return Pump([&] { return acknowledged_ >= target; });
  }
  // Runs the network until `done` (20 s at most; a failure is recorded).
  bool Pump(const std::function<bool()>& done) {
    const double end = Now() + 20;
    while (!done()) {
      if (Now() > end || !client_->Loop(20)) {
        ADD_FAILURE() << "the unit's publisher got no answer";
        return false;
      }
    }
    return true;
  }

  std::vector<std::string> receipts;

 private:
  std::string topic_;
  std::unique_ptr<uplink::MqttClient> client_;
  bool connected_ = false;
  bool subscribed_ = false;
  int acknowledged_ = 0;
};

// `count` Observations of unit-a (sessions of 10 repetitions each).
std::vector<std::string> Observations(int count, int first = 0) {
  std::vector<std::string> out;
  const auto unit = test::Unit("unit-a");
  for (int i = first; i < first + count; ++i)
    out.push_back(test::ObservationText(unit, i / 10, i % 10));
  return out;
}

class HubTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::FleetServersInstalled()) GTEST_SKIP() << test::kFleetServersNeeded;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::TempDir(std::string("hub_") + info->name());
    ASSERT_TRUE(broker_.Prepare(dir_));
    ASSERT_TRUE(broker_.Start());
    ASSERT_TRUE(postgres_.Start(dir_));
    ASSERT_TRUE(postgres_.CreateDatabase(kDatabase));
  }
  void TearDown() override {
    hubs_.clear();  // SIGKILL, as a crash would
    postgres_.Stop();
    broker_.Stop();
    std::error_code ignored;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ignored);
  }

  IngestOptions Options(const std::string& client_id) {
    IngestOptions options;
    options.mqtt = {"localhost",         broker_.port(),    30, client_id, broker_.Ca(),
                    broker_.Cert("hub"), broker_.Key("hub")};
    options.mqtt.session_expiry_s = 3600;
    options.share_group = "test-hubs";
    options.conninfo = postgres_.Conninfo(kDatabase);
    options.reconnect_min_s = 0.1;
    options.reconnect_max_s = 0.4;
    options.schema = test::UnitResourceSchema();
    return options;
  }

  bool StepUntil(ResultIngest& ingest, const std::function<bool()>& done, double seconds = 15) {
    const double end = Now() + seconds;
    while (!done()) {
      if (Now() > end) return false;
      ingest.Step(Now(), 10);
    }
    return true;
  }
  void StepFor(ResultIngest& ingest, double seconds) {
    const double end = Now() + seconds;
    while (Now() < end) ingest.Step(Now(), 10);
  }

  long long Stored(const std::string& where = "") {
    return postgres_.Count(kDatabase, "SELECT count(*) FROM resources" + where);
  }

  // Starts the vtherapist-hub program as `client_id`; waits until it has subscribed.
  test::HubProgram& StartHub(const std::string& client_id) {
    hubs_.push_back(
        std::make_unique<test::HubProgram>(broker_, postgres_.Uri(kDatabase), client_id));
    hubs_.back()->Start();
    return *hubs_.back();
  }
  // Ends `hub` with `signal` and returns its wait status.
  int EndHub(test::HubProgram& hub, int signal) { return hub.End(signal); }

  fs::path dir_;
  test::TestBroker broker_;
  test::TestPostgres postgres_;
  std::vector<std::unique_ptr<test::HubProgram>> hubs_;
};

TEST_F(HubTest, StoresEveryMessageOnceWithItsColumns) {
  ResultIngest ingest(Options("hub-1"));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  std::vector<std::string> messages = Observations(20);
  messages.push_back(test::EncounterText(test::Unit("unit-a"), 0));
  messages.push_back(test::ServiceRequestText(test::Unit("unit-a"), 0));
  ASSERT_TRUE(unit.Publish(messages));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().stored == 22; }))
      << ingest.last_error();
  StepFor(ingest, 0.3);  // nothing more comes
  EXPECT_EQ(ingest.counts().received, 22);
  EXPECT_EQ(Stored(), 22);
  EXPECT_EQ(Stored(" WHERE resource_type = 'Observation' AND site = 'clinic' AND unit = 'unit-a' "
                   "AND effective IS NOT NULL AND received_by = 'hub-1'"),
            20);
  // The resource is kept whole: its JSON is what the unit sent.
  const nlohmann::json first = nlohmann::json::parse(messages[0]);
  EXPECT_EQ(nlohmann::json::parse(
                postgres_.Query(kDatabase, "SELECT resource FROM resources WHERE id = '" +
                                               first["id"].get<std::string>() + "'")),
            first);
  // An Observation, its Encounter and its ServiceRequest share the encounter column.
  EXPECT_EQ(Stored(" WHERE encounter = (SELECT id FROM resources WHERE resource_type = "
                   "'Encounter')"),
            12);
  EXPECT_EQ(postgres_.Query(kDatabase, "SELECT count(DISTINCT patient) FROM resources"), "2");
}

TEST_F(HubTest, AMessageDeliveredTwiceIsStoredOnce) {
  ResultIngest ingest(Options("hub-1"));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  const std::vector<std::string> one = Observations(1);
  ASSERT_TRUE(unit.Publish({one[0], one[0]}));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().received == 2; }));
  ASSERT_TRUE(unit.Publish(one));  // a unit's resend after a lost PUBACK
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().received == 3; }));
  EXPECT_EQ(ingest.counts().stored, 1);
  EXPECT_EQ(ingest.counts().duplicates, 2);
  EXPECT_EQ(Stored(), 1);
}

TEST_F(HubTest, EachMessageIsReceiptedToItsUnitOnceStoredOrRefused) {
  ResultIngest ingest(Options("hub-1"));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  const std::vector<std::string> two = Observations(2);
  nlohmann::json invalid = nlohmann::json::parse(Observations(1, 2)[0]);
  invalid.erase("subject");
  ASSERT_TRUE(unit.Publish({two[0], two[1], two[0], invalid.dump(), "{\"resourceType\""}));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().received == 5; }));
  const auto id = [](const std::string& text) {
    return nlohmann::json::parse(text)["id"].get<std::string>();
  };
  // Stored, stored, a duplicate, a rejection whose id can be read (by that id, then by the
  // digest of the message, since the id may not be its row's), and one by the digest of the
  // message that is not even JSON: its unit finds the row by what it sent.
  ASSERT_TRUE(unit.Pump([&] {
    ingest.Step(Now(), 10);
    return unit.receipts.size() >= 6;
  }));
  EXPECT_EQ(unit.receipts,
            (std::vector<std::string>{"stored " + id(two[0]), "stored " + id(two[1]),
                                      "duplicate " + id(two[0]), "rejected " + id(invalid.dump()),
                                      "rejected-message " + uplink::MessageDigest(invalid.dump()),
                                      "unreadable " + uplink::MessageDigest("{\"resourceType\"")}));
  EXPECT_EQ(ingest.counts().receipts, 6);
  // Both refusals are kept whole in the quarantine, with their reason.
  EXPECT_EQ(
      postgres_.Query(kDatabase, "SELECT count(*) FROM rejected_messages WHERE resource_id = '" +
                                     id(invalid.dump()) + "' AND reason LIKE '%subject%'"),
      "1");
  EXPECT_EQ(postgres_.Query(kDatabase,
                            "SELECT convert_from(payload, 'UTF8') FROM rejected_messages WHERE "
                            "resource_id IS NULL AND digest = '" +
                                uplink::MessageDigest("{\"resourceType\"") + "'"),
            "{\"resourceType\"");
  EXPECT_EQ(ingest.counts().quarantined, 2);
}

TEST_F(HubTest, BadMessagesAreRejectedCountedAndTheStreamGoesOn) {
  IngestOptions options = Options("hub-1");
  options.max_message_bytes = 8192;
  ResultIngest ingest(options);
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  nlohmann::json invalid = nlohmann::json::parse(Observations(1, 1)[0]);
  invalid.erase("subject");
  nlohmann::json nul = nlohmann::json::parse(Observations(1, 2)[0]);
  nul["note"] = nlohmann::json::array({{{"text", std::string("a\0b", 3)}}});  // jsonb refuses
  const std::vector<std::string> bad = {
      "{\"resourceType\": \"Observation\", ",             // malformed
      std::string(9000, ' ') + Observations(1, 3)[0],     // oversized
      invalid.dump(),                                     // schema-invalid
      test::ObservationText(test::Unit("unit-b"), 0, 4),  // another unit's
      nul.dump(),                                         // PostgreSQL refuses it
  };
  ASSERT_TRUE(unit.Publish(bad));
  ASSERT_TRUE(unit.Publish(Observations(1, 5)));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().received == 6; }))
      << ingest.last_error();
  EXPECT_EQ(ingest.counts().rejected, 5);
  EXPECT_EQ(ingest.counts().stored, 1);
  EXPECT_EQ(ingest.counts().database_failures, 0);
  EXPECT_EQ(Stored(), 1);
  EXPECT_EQ(postgres_.Count(kDatabase, "SELECT count(*) FROM rejected_messages"), 5);
  EXPECT_TRUE(ingest.subscribed());
}

TEST_F(HubTest, AResourceThatBreaksTheFhirSchemaIsRejectedAndQuarantined) {
  ResultIngest ingest(Options("hub-1"));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  // Each passes the hub's own checks (result_message.h) and breaks FHIR R4: an element R4's
  // Observation does not have, a quantity whose value is a string, a string of the wrong
  // pattern, and a string longer than the schema check takes.
  std::vector<nlohmann::json> broken;
  for (int i = 0; i < 4; ++i) broken.push_back(nlohmann::json::parse(Observations(1, i)[0]));
  broken[0]["patientName"] = "Jane Roe";
  broken[1]["component"][0]["valueQuantity"]["value"] = "7";
  broken[2]["component"][0]["code"]["coding"][0]["code"] = "duration ";  // a code ends in no space
  broken[3]["note"] = {{{"text", std::string(kMaxSchemaStringBytes + 1, 'x')}}};
  std::vector<std::string> texts;
  for (const nlohmann::json& resource : broken) texts.push_back(resource.dump());
  ASSERT_TRUE(unit.Publish(texts));
  ASSERT_TRUE(unit.Publish(Observations(1, 9)));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().received == 5; }));
  EXPECT_EQ(ingest.counts().rejected, 4);
  EXPECT_EQ(ingest.counts().stored, 1);
  EXPECT_EQ(postgres_.Query(kDatabase,
                            "SELECT count(*) FROM rejected_messages WHERE reason LIKE "
                            "'%does not conform to FHIR R4%'"),
            "3");
  EXPECT_EQ(postgres_.Query(kDatabase,
                            "SELECT count(*) FROM rejected_messages WHERE reason LIKE "
                            "'%the schema check''s limit%'"),
            "1");
}

TEST_F(HubTest, ADatabaseThatGoesAwayLosesNothing) {
  ResultIngest ingest(Options("hub-1"));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.subscribed(); })) << ingest.last_error();
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  ASSERT_TRUE(unit.Publish(Observations(2)));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().stored == 2; }));

  postgres_.Stop();
  ASSERT_TRUE(unit.Publish(Observations(5, 2)));
  ASSERT_TRUE(StepUntil(ingest, [&] { return ingest.counts().database_failures >= 1; }));
  StepFor(ingest, 0.5);
  EXPECT_FALSE(ingest.subscribed());
  EXPECT_NE(ingest.last_error().find("postgresql"), std::string::npos) << ingest.last_error();

  ASSERT_TRUE(postgres_.Restart());
  ASSERT_TRUE(StepUntil(ingest, [&] { return Stored() == 7 && ingest.subscribed(); }))
      << ingest.last_error();
  StepFor(ingest, 0.3);
  EXPECT_EQ(Stored(), 7);
  EXPECT_EQ(ingest.counts().stored, 7);
}

TEST_F(HubTest, AHubKilledMidTransactionLosesNothing) {
  test::HubProgram& hub = StartHub("hub-1");
  ASSERT_FALSE(HasFailure());
  // A lock held by the test makes the hub's INSERT wait inside its message callback: killed
  // there, the hub has neither committed nor acknowledged.
  test::TestPostgres::Connection lock(postgres_.Conninfo(kDatabase));
  ASSERT_TRUE(lock.Exec("BEGIN"));
  ASSERT_TRUE(lock.Exec("LOCK TABLE resources IN EXCLUSIVE MODE"));
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  ASSERT_TRUE(unit.Publish(Observations(3)));
  ASSERT_TRUE(WaitFor(
      [&] {
        return postgres_.Count("postgres",
                               "SELECT count(*) FROM pg_stat_activity WHERE wait_event_type = "
                               "'Lock' AND query LIKE 'INSERT INTO resources%'") == 1;
      },
      10));
  const int status = EndHub(hub, SIGKILL);
  EXPECT_TRUE(WIFSIGNALED(status));
  ASSERT_TRUE(lock.Exec("ROLLBACK"));
  EXPECT_TRUE(WaitFor(
      [&] {
        return postgres_.Count("postgres",
                               "SELECT count(*) FROM pg_stat_activity WHERE "
                               "query LIKE 'INSERT INTO resources%'") == 0;
      },
      10));
  EXPECT_EQ(Stored(), 0);  // the killed transaction never committed

  // The same hub again: its session gives back what it had not acknowledged.
  test::HubProgram& again = StartHub("hub-1");
  EXPECT_TRUE(WaitFor([&] { return Stored() == 3; }, 15)) << Stored();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(Stored(), 3);
  EXPECT_EQ(WEXITSTATUS(EndHub(again, SIGTERM)), 0);
  EXPECT_NE(ReadText(dir_ / "hub-1.log").find("3 received, 3 stored"), std::string::npos)
      << ReadText(dir_ / "hub-1.log");
}

TEST_F(HubTest, AHubKilledMidStreamAndRestartedLosesAndDoublesNothing) {
  constexpr int kMessages = 300;
  test::HubProgram& hub = StartHub("hub-1");
  ASSERT_FALSE(HasFailure());
  UnitPublisher unit;
  ASSERT_TRUE(unit.Connect(broker_, "unit-a"));
  ASSERT_TRUE(unit.Publish(Observations(kMessages)));
  ASSERT_TRUE(WaitFor([&] { return Stored() >= kMessages / 4; }, 20));
  EndHub(hub, SIGKILL);
  const long long at_kill = Stored();
  EXPECT_LT(at_kill, kMessages) << "the hub was not killed mid-stream; make the stream longer";
  test::HubProgram& again = StartHub("hub-1");
  EXPECT_TRUE(WaitFor([&] { return Stored() == kMessages; }, 30)) << Stored();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(Stored(), kMessages);
  EXPECT_EQ(postgres_.Query(kDatabase, "SELECT count(DISTINCT id) FROM resources"),
            std::to_string(kMessages));
  EXPECT_EQ(WEXITSTATUS(EndHub(again, SIGTERM)), 0);
}

TEST_F(HubTest, TwoHubsSharingTheSubscriptionSplitTheStreamAndStoreEverythingOnce) {
  constexpr int kMessages = 200;
  StartHub("hub-1");
  StartHub("hub-2");
  ASSERT_FALSE(HasFailure());
  UnitPublisher unit_a, unit_b;
  ASSERT_TRUE(unit_a.Connect(broker_, "unit-a"));
  ASSERT_TRUE(unit_b.Connect(broker_, "unit-b"));
  ASSERT_TRUE(unit_a.Publish(Observations(kMessages / 2)));
  std::vector<std::string> of_b;
  for (int i = 0; i < kMessages / 2; ++i) {
    of_b.push_back(test::ObservationText(test::Unit("unit-b"), i / 10, i % 10));
  }
  ASSERT_TRUE(unit_b.Publish(of_b));
  EXPECT_TRUE(WaitFor([&] { return Stored() == kMessages; }, 30)) << Stored();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(Stored(), kMessages);
  const long long by_1 = Stored(" WHERE received_by = 'hub-1'");
  const long long by_2 = Stored(" WHERE received_by = 'hub-2'");
  EXPECT_EQ(by_1 + by_2, kMessages);
  // The broker hands a shared subscription's messages round, one to each: neither hub idles.
  EXPECT_GT(by_1, kMessages / 4);
  EXPECT_GT(by_2, kMessages / 4);
  EXPECT_EQ(Stored(" WHERE unit = 'unit-b'"), kMessages / 2);
}

TEST_F(HubTest, TheProgramRefusesABadFileOrACertificateNotTheHubs) {
  const std::string binary = test::HubBinary();
  const fs::path config = dir_ / "bad.toml";
  std::ofstream(config) << "[broker]\nhost = \"localhost\"\nport = 0\nca_file = \"a\"\n"
                        << "cert_file = \"b\"\nkey_file = \"c\"\n[database]\nconninfo = \"x\"\n";
  const std::string run =
      binary + " --config '" + config.string() + "' 2>'" + (dir_ / "bad.log").string() + "'";
  EXPECT_EQ(WEXITSTATUS(std::system(run.c_str())), 78);
  EXPECT_NE(ReadText(dir_ / "bad.log").find(config.string() + ":3: broker.port: 0 is outside"),
            std::string::npos)
      << ReadText(dir_ / "bad.log");
  std::ofstream(config) << "[broker]\nhost = \"localhost\"\nca_file = \"" << broker_.Ca()
                        << "\"\ncert_file = \"" << broker_.Cert("unit-a") << "\"\nkey_file = \""
                        << broker_.Key("unit-a") << "\"\n[database]\nconninfo = \"x\"\n";
  EXPECT_EQ(WEXITSTATUS(std::system(run.c_str())), 78);
  EXPECT_NE(ReadText(dir_ / "bad.log").find("the certificate is for \"unit-a\", not \"hub\""),
            std::string::npos)
      << ReadText(dir_ / "bad.log");
}

}  // namespace
}  // namespace vt::daemon::hub
