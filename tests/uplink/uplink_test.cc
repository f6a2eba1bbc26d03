// The uplink against a real Mosquitto with the shipped configuration (test_broker.h): every row
// arrives once and leaves the outbox only once the hub's receipt has come; a row whose receipt
// does not come is offered again, at once when the hub is past it, as a sparse probe while no
// receipt comes at all; rows written while the broker is down drain in order; a certificate of
// another CA and a publish on another unit's topic are refused. And the vtherapist-uplink program
// from its configuration.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/store/session_store.h"
#include "daemon/uplink/certificate_name.h"
#include "daemon/uplink/mqtt_client.h"
#include "daemon/uplink/outbox_publisher.h"
#include "daemon/uplink/receipt.h"
#include "test_broker.h"
#include "test_support.h"

namespace vt::daemon::uplink {
namespace {

namespace fs = std::filesystem;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The resource id of a test row's payload, {"resourceType":"Observation","id":"obs-N"}.
std::string IdOf(std::string_view payload) {
  const size_t start = payload.find("\"id\":\"") + 6;
  return std::string(payload.substr(start, payload.find('"', start) - start));
}

// The hub's side, as a test sees it: a persistent session (CN "hub") subscribed to every
// unit's results, keeping what arrives and sending the unit its receipt for each, as the hub does
// once it has stored it (unless `receipts` is false, or the id is in `withheld`).
class TestSubscriber {
 public:
  bool Connect(const test::TestBroker& broker) {
    MqttClient::Callbacks callbacks;
    callbacks.connected = [this](int code, std::string_view) { connected_ = code == 0; };
    callbacks.subscribed = [this](int granted_qos) { subscribed_ = granted_qos <= 2; };
    callbacks.message = [this](std::string_view topic, std::string_view payload) {
      topics.emplace_back(topic);
      payloads.emplace_back(payload);
      const std::string id = IdOf(payload);
      if (!receipts || std::count(withheld.begin(), withheld.end(), id) > 0) return;
      Receipt(std::string(topic), id);
    };
    auto client = MqttClient::Create({"localhost", broker.port(), 30, "test-hub", broker.Ca(),
                                      broker.Cert("hub"), broker.Key("hub")},
                                     std::move(callbacks));
    if (!client) {
      ADD_FAILURE() << client.error().Message();
      return false;
    }
    client_ = std::move(*client);
    connected_ = subscribed_ = false;
    if (auto connected = client_->Connect(); !connected) {
      ADD_FAILURE() << connected.error().Message();
      return false;
    }
    if (!PumpUntil([&] { return connected_; })) return false;
    if (auto subscribed = client_->Subscribe("vtherapist/+/+/results"); !subscribed) return false;
    return PumpUntil([&] { return subscribed_; });
  }
  // Runs the network until `done` or 5 s.
  bool PumpUntil(const std::function<bool()>& done, double seconds = 5.0) {
    const double end = Now() + seconds;
    while (!done()) {
      if (Now() > end) return false;
      if (!client_->Loop(20)) return false;
    }
    return true;
  }
  void Pump(double seconds) {
    const double end = Now() + seconds;
    while (Now() < end) (void)client_->Loop(20);
  }
  // Sends the receipt for resource `id` that came on the results topic `topic`.
  void Receipt(const std::string& topic, const std::string& id,
               ReceiptOutcome outcome = ReceiptOutcome::kStored) {
    const std::string receipts_topic = topic.substr(0, topic.rfind('/')) + "/receipts";
    EXPECT_TRUE(client_->Publish(receipts_topic, ReceiptText({outcome, id})));
  }
  // How many times `payload` arrived.
  long Count(const std::string& payload) const {
    return std::count(payloads.begin(), payloads.end(), payload);
  }

  std::vector<std::string> topics, payloads;
  bool receipts = true;
  std::vector<std::string> withheld;

 private:
  std::unique_ptr<MqttClient> client_;
  bool connected_ = false;
  bool subscribed_ = false;
};

class UplinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v mosquitto >/dev/null && command -v openssl >/dev/null") != 0) {
      GTEST_SKIP() << "mosquitto and openssl are needed (scripts/install-deps)";
    }
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::TempDir(std::string("uplink_") + info->name());
    ASSERT_TRUE(broker_.Prepare(dir_));
    ASSERT_TRUE(broker_.Start());
    auto store = SessionStore::Open((dir_ / "sessions.db").string());
    ASSERT_TRUE(store) << store.error().Message();
    store_.emplace(std::move(*store));
  }
  void TearDown() override {
    broker_.Stop();
    std::error_code ignored;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ignored);
  }

  // The uplink of unit `identity`'s certificate, publishing on unit `topic_unit`'s topic.
  PublisherOptions Options(const std::string& identity, const std::string& topic_unit = "") {
    PublisherOptions options;
    options.mqtt = {"localhost",
                    broker_.port(),
                    30,
                    "vtherapist-clinic-" + identity,
                    broker_.Ca(),
                    broker_.Cert(identity),
                    broker_.Key(identity)};
    options.topic = ResultsTopic("clinic", topic_unit.empty() ? identity : topic_unit);
    options.receipts_topic = ReceiptsTopic("clinic", topic_unit.empty() ? identity : topic_unit);
    options.max_inflight = 3;  // fewer than the rows, so the outbox is read in several turns
    options.reconnect_min_s = 0.1;
    options.reconnect_max_s = 0.4;
    return options;
  }

  void AddRows(int first, int count) {
    std::vector<OutboxEntry> entries;
    for (int i = first; i < first + count; ++i) {
      entries.push_back(
          {"Observation", "obs-" + std::to_string(i),
           "{\"resourceType\":\"Observation\",\"id\":\"obs-" + std::to_string(i) + "\"}",
           "2024-05-01T09:30:00+00:00"});
    }
    ASSERT_EQ(store_->AddToOutbox(entries).value(), count);
  }
  int64_t Pending() { return store_->Outbox().value().pending; }

  // Steps `publisher` (and the subscriber) until `done` or `seconds`.
  bool StepUntil(OutboxPublisher& publisher, TestSubscriber* subscriber,
                 const std::function<bool()>& done, double seconds = 10.0) {
    const double end = Now() + seconds;
    while (!done()) {
      if (Now() > end) return false;
      publisher.Step(Now(), 10);
      if (subscriber != nullptr) subscriber->Pump(0.01);
    }
    return true;
  }

  // Steps `publisher` (and the subscriber) for `seconds`.
  void StepFor(OutboxPublisher& publisher, TestSubscriber* subscriber, double seconds) {
    StepUntil(
        publisher, subscriber, [] { return false; }, seconds);
  }

  static std::string Payload(int i) {
    return "{\"resourceType\":\"Observation\",\"id\":\"obs-" + std::to_string(i) + "\"}";
  }

  fs::path dir_;
  test::TestBroker broker_;
  std::optional<SessionStore> store_;
};

TEST_F(UplinkTest, EveryRowArrivesOnceInOrderAndLeavesTheOutbox) {
  TestSubscriber hub;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 8);
  OutboxPublisher publisher(&*store_, Options("unit-a"));
  ASSERT_TRUE(
      StepUntil(publisher, &hub, [&] { return Pending() == 0 && hub.payloads.size() == 8; }))
      << publisher.last_error() << "\n"
      << broker_.Log();
  hub.Pump(0.3);  // nothing more comes
  ASSERT_EQ(hub.payloads.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(hub.payloads[static_cast<size_t>(i)], Payload(i + 1));
    EXPECT_EQ(hub.topics[static_cast<size_t>(i)], "vtherapist/clinic/unit-a/results");
  }
  EXPECT_EQ(publisher.acknowledged(), 8);
  EXPECT_EQ(publisher.inflight(), 0u);
}

TEST_F(UplinkTest, RowsWrittenWhileTheBrokerIsDownDrainInOrderOnceItIsBack) {
  TestSubscriber hub;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 2);
  OutboxPublisher publisher(&*store_, Options("unit-a"));
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return hub.payloads.size() == 2; }));
  ASSERT_TRUE(StepUntil(publisher, nullptr, [&] { return Pending() == 0; }));

  broker_.Stop();
  AddRows(3, 7);
  const int64_t failures = publisher.connection_failures();
  ASSERT_TRUE(StepUntil(publisher, nullptr,
                        [&] { return publisher.connection_failures() >= failures + 2; }));
  EXPECT_FALSE(publisher.connected());
  EXPECT_EQ(Pending(), 7);  // nothing leaves the outbox while nothing is acknowledged

  ASSERT_TRUE(broker_.Start());
  TestSubscriber back;  // the hub's persistent session, on a new connection
  ASSERT_TRUE(back.Connect(broker_));
  ASSERT_TRUE(
      StepUntil(publisher, &back, [&] { return Pending() == 0 && back.payloads.size() >= 7; }))
      << publisher.last_error() << "\n"
      << broker_.Log();
  back.Pump(0.3);
  ASSERT_EQ(back.payloads.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(back.payloads[static_cast<size_t>(i)], Payload(i + 3));
}

TEST_F(UplinkTest, ACertificateFromAnotherCaIsRefused) {
  TestSubscriber hub;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 2);
  OutboxPublisher rogue(&*store_, Options("rogue-unit-a", "unit-a"));
  ASSERT_TRUE(StepUntil(rogue, &hub, [&] { return rogue.connection_failures() >= 2; }));
  EXPECT_FALSE(rogue.connected());
  EXPECT_EQ(rogue.acknowledged(), 0);
  EXPECT_EQ(Pending(), 2);
  EXPECT_TRUE(hub.payloads.empty());
  // The same rows with the unit's own certificate go through.
  OutboxPublisher unit(&*store_, Options("unit-a"));
  EXPECT_TRUE(StepUntil(unit, &hub, [&] { return hub.payloads.size() == 2; }));
}

TEST_F(UplinkTest, AUnitPublishingOnAnotherUnitsTopicReachesNoOne) {
  TestSubscriber hub;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 2);
  // unit-b's certificate on unit-a's topic: the broker acknowledges (MQTT 3.1.1 has no refusal)
  // and drops them, which is why vtherapist-uplink refuses a certificate not its own.
  OutboxPublisher impostor(&*store_, Options("unit-b", "unit-a"));
  ASSERT_TRUE(StepUntil(impostor, &hub, [&] { return impostor.acknowledged() == 2; }));
  hub.Pump(0.3);
  EXPECT_TRUE(hub.payloads.empty());
  // Nor are they lost: no receipt came for them, so they are still in the outbox.
  EXPECT_EQ(Pending(), 2);
  // unit-b on its own topic is delivered: the ACL, not the path, dropped the first two.
  AddRows(3, 1);
  OutboxPublisher own(&*store_, Options("unit-b"));
  ASSERT_TRUE(StepUntil(own, &hub, [&] { return hub.payloads.size() == 3 && Pending() == 0; }));
  EXPECT_EQ(hub.topics[0], "vtherapist/clinic/unit-b/results");
  EXPECT_EQ(hub.payloads, (std::vector<std::string>{Payload(1), Payload(2), Payload(3)}));
}

TEST_F(UplinkTest, ARowLeavesTheOutboxOnlyWithItsReceipt) {
  TestSubscriber hub;
  hub.receipts = false;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 4);
  OutboxPublisher publisher(&*store_, Options("unit-a"));
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return publisher.acknowledged() == 4; }));
  StepFor(publisher, &hub, 0.3);
  EXPECT_EQ(Pending(), 4);  // the broker has them all, the hub has confirmed none
  EXPECT_EQ(publisher.unconfirmed(), 4u);
  hub.Receipt("vtherapist/clinic/unit-a/results", "obs-2");
  hub.Receipt("vtherapist/clinic/unit-a/results", "obs-4");
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return Pending() == 2; }));
  auto left = store_->OutboxAfter(0, 10);
  ASSERT_TRUE(left);
  ASSERT_EQ(left->size(), 2u);
  EXPECT_EQ(left->at(0).entry.resource_id, "obs-1");
  EXPECT_EQ(left->at(1).entry.resource_id, "obs-3");
  EXPECT_EQ(publisher.receipts(), 2);
  EXPECT_EQ(hub.payloads.size(), 4u);  // nothing was sent twice meanwhile
}

TEST_F(UplinkTest, ARowTheHubCouldNotReadLeavesTheOutboxByItsDigest) {
  TestSubscriber hub;
  hub.receipts = false;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 3);
  OutboxPublisher publisher(&*store_, Options("unit-a"));
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return publisher.acknowledged() == 3; }));
  // A digest of bytes no row holds names nothing; the digest of what row 2 sent names it.
  hub.Receipt("vtherapist/clinic/unit-a/results", MessageDigest("not a row"),
              ReceiptOutcome::kUnreadable);
  hub.Receipt("vtherapist/clinic/unit-a/results", MessageDigest(Payload(2)),
              ReceiptOutcome::kUnreadable);
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return Pending() == 2; }));
  auto left = store_->OutboxAfter(0, 10);
  ASSERT_TRUE(left);
  ASSERT_EQ(left->size(), 2u);
  EXPECT_EQ(left->at(0).entry.resource_id, "obs-1");
  EXPECT_EQ(left->at(1).entry.resource_id, "obs-3");
  EXPECT_EQ(publisher.rejected(), 1);
  EXPECT_EQ(publisher.receipts(), 1);
}

TEST_F(UplinkTest, ARowWhoseReceiptDoesNotComeIsOfferedAgainOnceTheHubIsPastIt) {
  TestSubscriber hub;
  hub.withheld = {"obs-2"};  // as if the broker had lost it after its PUBACK
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 3);
  OutboxPublisher publisher(&*store_, Options("unit-a"));
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return Pending() == 1; }));
  // A row published more than kReceiptOrderSlackS after it is receipted: the hub is past obs-2.
  StepFor(publisher, &hub, kReceiptOrderSlackS + 0.2);
  EXPECT_EQ(hub.Count(Payload(2)), 1);
  hub.withheld.clear();
  AddRows(4, 1);
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return Pending() == 0; }));
  EXPECT_EQ(hub.Count(Payload(2)), 2);
  EXPECT_EQ(hub.Count(Payload(1)), 1);
  EXPECT_EQ(hub.Count(Payload(4)), 1);
  EXPECT_EQ(publisher.offered_again(), 1);
}

TEST_F(UplinkTest, WhileNoReceiptComesOneRowAtATimeIsOfferedAgainAtDoublingIntervals) {
  TestSubscriber hub;
  hub.receipts = false;  // the hub away: the broker keeps acknowledging, nothing is confirmed
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 5);
  PublisherOptions options = Options("unit-a");
  options.receipt_wait_s = 0.25;
  OutboxPublisher publisher(&*store_, options);
  ASSERT_TRUE(StepUntil(publisher, &hub, [&] { return publisher.acknowledged() == 5; }));
  // Probes 0.25 s after the connection, then 0.25, 0.5 and 1 s later: four within 2.2 s, each
  // the row that has waited longest since it was sent (1, 2, 3, 4), one at a time.
  StepFor(publisher, &hub, 2.2);
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(hub.Count(Payload(i)), 2) << i;
  EXPECT_EQ(hub.Count(Payload(5)), 1);
  EXPECT_EQ(Pending(), 5);
  // The hub back: the next probe's receipt shows it past the others, which go again.
  hub.receipts = true;
  ASSERT_TRUE(StepUntil(
      publisher, &hub, [&] { return Pending() == 0; }, 10));
  EXPECT_EQ(hub.Count(Payload(5)), 2);
  EXPECT_LE(hub.payloads.size(), 14u);
}

TEST_F(UplinkTest, TheProgramSendsTheOutboxFromItsConfiguration) {
  TestSubscriber hub;
  ASSERT_TRUE(hub.Connect(broker_));
  AddRows(1, 4);
  std::ofstream(dir_ / "site.key") << "a site secret of at least 16 bytes";
  const auto write_config = [&](const std::string& unit, const std::string& cert) {
    std::ofstream(dir_ / "unit.toml") << "[uplink]\nenabled = true\nbroker_host = \"localhost\"\n"
                                      << "broker_port = " << broker_.port() << "\n"
                                      << "ca_file = \"" << broker_.Ca() << "\"\n"
                                      << "cert_file = \"" << broker_.Cert(cert) << "\"\n"
                                      << "key_file = \"" << broker_.Key(cert) << "\"\n"
                                      << "site_id = \"clinic\"\nunit_id = \"" << unit << "\"\n"
                                      << "pseudonym_key_file = \"site.key\"\n";
  };
  const std::string run = "timeout 20 " + test::UplinkBinary() + " --config '" +
                          (dir_ / "unit.toml").string() + "' --db '" +
                          (dir_ / "sessions.db").string() + "' --exit-when-empty 2>" +
                          (dir_ / "uplink.log").string();
  // Another unit's certificate: refused before anything is sent (EX_CONFIG).
  write_config("unit-a", "unit-b");
  EXPECT_EQ(WEXITSTATUS(std::system(run.c_str())), 78);
  EXPECT_EQ(Pending(), 4);
  write_config("unit-a", "unit-a");
  // It exits once every row is receipted: the hub answers meanwhile.
  auto sent = std::async(std::launch::async, [&] { return std::system(run.c_str()); });
  while (sent.wait_for(std::chrono::milliseconds(0)) != std::future_status::ready) hub.Pump(0.02);
  ASSERT_EQ(WEXITSTATUS(sent.get()), 0) << std::ifstream(dir_ / "uplink.log").rdbuf();
  EXPECT_EQ(Pending(), 0);
  ASSERT_EQ(hub.payloads.size(), 4u);
  EXPECT_EQ(hub.payloads[3], Payload(4));
}

TEST(CertificateName, ReadsTheSubjectsCommonName) {
  if (std::system("command -v openssl >/dev/null") != 0) GTEST_SKIP() << "openssl is needed";
  const fs::path dir = test::TempDir("certificate_name");
  ASSERT_EQ(std::system(("cd '" + dir.string() +
                         "' && openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 "
                         "-nodes -keyout k.pem -out c.pem -days 1 -subj /O=clinic/CN=unit-9 "
                         ">/dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_EQ(CertificateCommonName((dir / "c.pem").string()).value(), "unit-9");
  auto missing = CertificateCommonName((dir / "none.pem").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().file, (dir / "none.pem").string());
  EXPECT_FALSE(CertificateCommonName((dir / "k.pem").string()));  // a key, not a certificate
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vt::daemon::uplink
