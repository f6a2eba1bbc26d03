// The store's outbox (daemon/store/outbox.h): rows in order, deleted once sent, bounded with the
// oldest kept, and written in the same transaction as the record they come from.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/message_catalogue.h"
#include "daemon/core/session_recorder.h"
#include "daemon/fleet/fhir_outbox_encoder.h"
#include "daemon/store/session_store.h"
#include "fault_vfs.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

class OutboxTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::TempDir(std::string("outbox_") + info->name());
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string DbPath() const { return (dir_ / "sessions.db").string(); }

  fs::path dir_;
};

OutboxEntry Entry(int n) {
  return {"Observation", "obs-" + std::to_string(n), "{\"n\":" + std::to_string(n) + "}",
          "2024-05-01T09:30:0" + std::to_string(n % 10) + "+00:00"};
}

SessionRecord MakeSession() {
  SessionRecord session;
  session.patient_id = "patient-0042";
  session.program = "shoulder week 3";
  session.started = "2024-05-01T09:30:00+00:00";
  session.clock = ClockKind::kVirtual;
  session.start_s = 0;
  return session;
}

ExerciseRecord MakeExercise(int64_t session_id) {
  ExerciseRecord exercise;
  exercise.session_id = session_id;
  exercise.name = "shoulder flexion";
  exercise.prescription.repetitions = 2;
  return exercise;
}

RepetitionRecord MakeRepetition(int64_t exercise_id, int index) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = index;
  r.start_s = 5.0 + index * 7.0;
  r.end_s = 11.0 + index * 7.0;
  r.metrics.rom_elevation_deg = 120;
  r.metrics.score = 80;
  return r;
}

std::shared_ptr<const OutboxEncoder> FhirEncoder() {
  return std::make_shared<fleet::FhirOutboxEncoder>(
      fleet::FleetIdentity{"clinic-7", "unit-3", "a site secret of 32 bytes, really"});
}

std::vector<OutboxRow> All(SessionStore& store) {
  auto rows = store.OutboxAfter(0, 1000);
  EXPECT_TRUE(rows) << rows.error().Message();
  return rows ? *rows : std::vector<OutboxRow>{};
}

TEST_F(OutboxTest, RowsComeBackInOrderAndLeaveWhenDeleted) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store) << store.error().Message();
  const std::vector<OutboxEntry> entries = {Entry(1), Entry(2), Entry(3)};
  ASSERT_EQ(store->AddToOutbox(entries).value(), 3);
  std::vector<OutboxRow> rows = All(*store);
  ASSERT_EQ(rows.size(), 3u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].entry, entries[i]);
    if (i > 0) {
      EXPECT_GT(rows[i].seq, rows[i - 1].seq);
    }
  }
  EXPECT_EQ(store->Outbox()->pending, 3);
  EXPECT_EQ(store->Outbox()->oldest_created, entries[0].created);
  // Paging: after the first row, one at a time.
  auto page = store->OutboxAfter(rows[0].seq, 1);
  ASSERT_TRUE(page);
  ASSERT_EQ(page->size(), 1u);
  EXPECT_EQ((*page)[0].seq, rows[1].seq);

  const std::vector<int64_t> sent = {rows[0].seq, rows[2].seq, 999};
  EXPECT_EQ(store->DeleteFromOutbox(sent).value(), 2);
  rows = All(*store);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].entry, entries[1]);
  EXPECT_EQ(store->Outbox()->pending, 1);
  // A sequence number is never reused, even that of the last row deleted.
  const int64_t last = sent[1];
  const std::vector<int64_t> rest = {rows[0].seq};
  ASSERT_TRUE(store->DeleteFromOutbox(rest));
  EXPECT_EQ(store->Outbox()->pending, 0);
  EXPECT_EQ(store->Outbox()->oldest_created, "");
  const std::vector<OutboxEntry> more = {Entry(4)};
  ASSERT_TRUE(store->AddToOutbox(more));
  EXPECT_GT(All(*store).at(0).seq, last);
}

TEST_F(OutboxTest, RowsSurviveReopeningAndAnotherConnectionDeletesThem) {
  {
    auto store = SessionStore::Open(DbPath());
    ASSERT_TRUE(store);
    const std::vector<OutboxEntry> entries = {Entry(1), Entry(2)};
    ASSERT_TRUE(store->AddToOutbox(entries));
  }
  auto service = SessionStore::Open(DbPath());
  auto uplink = SessionStore::Open(DbPath());
  ASSERT_TRUE(service && uplink);
  const std::vector<OutboxRow> rows = All(*uplink);
  ASSERT_EQ(rows.size(), 2u);
  const std::vector<int64_t> first = {rows[0].seq};
  ASSERT_TRUE(uplink->DeleteFromOutbox(first));
  EXPECT_EQ(service->Outbox()->pending, 1);
}

TEST_F(OutboxTest, AFullOutboxKeepsTheOldestAndCountsWhatItRefused) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(nullptr, /*capacity=*/3);
  const std::vector<OutboxEntry> first = {Entry(1), Entry(2)};
  const std::vector<OutboxEntry> second = {Entry(3), Entry(4), Entry(5)};
  EXPECT_EQ(store->AddToOutbox(first).value(), 2);
  EXPECT_EQ(store->AddToOutbox(second).value(), 1);
  std::vector<OutboxRow> rows = All(*store);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].entry.resource_id, "obs-1");
  EXPECT_EQ(rows[2].entry.resource_id, "obs-3");
  EXPECT_EQ(store->Outbox()->refused, 2);
  // Room again once rows were sent.
  const std::vector<int64_t> sent = {rows[0].seq};
  ASSERT_TRUE(store->DeleteFromOutbox(sent));
  const std::vector<OutboxEntry> third = {Entry(6)};
  EXPECT_EQ(store->AddToOutbox(third).value(), 1);
  EXPECT_EQ(store->Outbox()->pending, 3);
}

TEST_F(OutboxTest, AFullOutboxStillStoresTheRepetition) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder(), /*capacity=*/2);
  const int64_t session = store->BeginSession(MakeSession()).value();
  const int64_t exercise = store->BeginExercise(MakeExercise(session)).value();  // row 1
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 0)));                // row 2
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 1)));                // refused
  EXPECT_EQ(store->Repetitions(exercise)->size(), 2u);
  EXPECT_EQ(store->Outbox()->pending, 2);
  EXPECT_EQ(store->Outbox()->refused, 1);
}

TEST_F(OutboxTest, TheEncoderFillsTheOutboxAsASessionIsWritten) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  // Without an encoder nothing is queued.
  const int64_t before = store->BeginSession(MakeSession()).value();
  ASSERT_TRUE(store->BeginExercise(MakeExercise(before)));
  EXPECT_EQ(store->Outbox()->pending, 0);

  store->SetOutboxEncoder(FhirEncoder());
  const int64_t session = store->BeginSession(MakeSession()).value();
  const int64_t exercise = store->BeginExercise(MakeExercise(session)).value();
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 0)));
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 1)));
  ASSERT_TRUE(store->AddEvent({session, 3.0, "state", "countdown"}));
  ASSERT_TRUE(store->EndSession(
      session, {"2024-05-01T09:31:00+00:00", SessionStatus::kCompleted, "2 of 2"}));
  const std::vector<OutboxRow> rows = All(*store);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].entry.resource_type, "ServiceRequest");
  EXPECT_EQ(rows[1].entry.resource_type, "Observation");
  EXPECT_EQ(rows[2].entry.resource_type, "Observation");
  EXPECT_EQ(rows[3].entry.resource_type, "Encounter");
  const auto first = nlohmann::json::parse(rows[1].entry.payload);
  const auto second = nlohmann::json::parse(rows[2].entry.payload);
  const auto encounter = nlohmann::json::parse(rows[3].entry.payload);
  EXPECT_EQ(first["id"], rows[1].entry.resource_id);
  EXPECT_NE(first["id"], second["id"]);
  EXPECT_EQ(first["effectiveDateTime"], "2024-05-01T09:30:05.000Z");
  EXPECT_EQ(second["effectiveDateTime"], "2024-05-01T09:30:12.000Z");
  EXPECT_EQ(first["encounter"]["reference"], "Encounter/" + rows[3].entry.resource_id);
  EXPECT_EQ(encounter["status"], "finished");
  EXPECT_EQ(encounter["extension"][0]["valueCode"], "completed");
}

TEST_F(OutboxTest, SessionsFoundOpenAtStartAreSentAsInterrupted) {
  {
    auto crashed = SessionStore::Open(DbPath());
    ASSERT_TRUE(crashed);
    ASSERT_TRUE(crashed->BeginSession(MakeSession()));
  }
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder());
  ASSERT_EQ(store->EndOpenSessionsAsInterrupted("2024-05-02T08:00:00+00:00").value(), 1);
  const std::vector<OutboxRow> rows = All(*store);
  ASSERT_EQ(rows.size(), 1u);
  const auto encounter = nlohmann::json::parse(rows[0].entry.payload);
  EXPECT_EQ(encounter["extension"][0]["valueCode"], "interrupted");
  EXPECT_EQ(encounter["period"]["end"], "2024-05-02T08:00:00.000Z");
}

TEST_F(OutboxTest, ARepetitionThatIsNotStoredLeavesNoOutboxRow) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder());
  // A repetition of an exercise that does not exist is refused: no row of either kind.
  EXPECT_FALSE(store->AddRepetition(MakeRepetition(/*exercise_id=*/77, 0)));
  EXPECT_EQ(store->Outbox()->pending, 0);
}

TEST_F(OutboxTest, AnOutboxRowThatCannotBeWrittenRollsTheRepetitionBack) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder());
  const int64_t session = store->BeginSession(MakeSession()).value();
  const int64_t exercise = store->BeginExercise(MakeExercise(session)).value();
  // Another connection makes every insert into the outbox fail from now on.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(DbPath().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TRIGGER refuse BEFORE INSERT ON outbox "
                         "BEGIN SELECT RAISE(ABORT, 'refused by the test'); END;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  auto added = store->AddRepetition(MakeRepetition(exercise, 0));
  ASSERT_FALSE(added);
  EXPECT_NE(added.error().reason.find("refused by the test"), std::string::npos)
      << added.error().Message();
  EXPECT_TRUE(store->Repetitions(exercise)->empty());
  EXPECT_EQ(store->Outbox()->pending, 1);  // the exercise's ServiceRequest only
}

TEST_F(OutboxTest, AFailedCommitLeavesNeitherTheRepetitionNorItsRow) {
  FaultVfs::Register();
  auto store = SessionStore::Open(DbPath(), FaultVfs::kName);
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder());
  const int64_t session = store->BeginSession(MakeSession()).value();
  const int64_t exercise = store->BeginExercise(MakeExercise(session)).value();
  FaultVfs::Set(SQLITE_FULL);
  EXPECT_FALSE(store->AddRepetition(MakeRepetition(exercise, 0)));
  FaultVfs::Clear();
  EXPECT_TRUE(store->Repetitions(exercise)->empty());
  EXPECT_EQ(store->Outbox()->pending, 1);
  EXPECT_EQ(All(*store).size(), 1u);
  // The retry stores both.
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 0)));
  EXPECT_EQ(store->Outbox()->pending, 2);
}

// An encoder that throws: the record is stored, the entry counted as refused.
class ThrowingEncoder : public OutboxEncoder {
 public:
  std::vector<OutboxEntry> ExerciseBegun(const StoredSession&,
                                         const Stored<ExerciseRecord>&) const override {
    return {};
  }
  std::vector<OutboxEntry> RepetitionAdded(const StoredSession&, const Stored<ExerciseRecord>&,
                                           const Stored<RepetitionRecord>&) const override {
    throw std::runtime_error("cannot encode");
  }
  std::vector<OutboxEntry> SessionEnded(const StoredSession&,
                                        std::span<const Stored<EventRecord>>) const override {
    return {};
  }
};

TEST_F(OutboxTest, AnEncoderThatThrowsCostsTheRowNotTheRepetition) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(std::make_shared<ThrowingEncoder>());
  const int64_t session = store->BeginSession(MakeSession()).value();
  const int64_t exercise = store->BeginExercise(MakeExercise(session)).value();
  ASSERT_TRUE(store->AddRepetition(MakeRepetition(exercise, 0)));
  EXPECT_EQ(store->Repetitions(exercise)->size(), 1u);
  EXPECT_EQ(store->Outbox()->pending, 0);
  EXPECT_EQ(store->Outbox()->refused, 1);
}

TEST_F(OutboxTest, TheRecorderSaysWhatWaitsToBeSent) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder());
  StoreRecorder recorder(&*store);
  recorder.WatchOutbox();
  EXPECT_EQ(recorder.StatusText(), "");
  recorder.SessionStarted(MakeSession());
  config::ProgramExercise exercise;
  exercise.entry.name = "abduction";
  exercise.entry.demonstration = "demonstration.csv";
  recorder.ExerciseStarted(0, exercise, 120.0);
  RepetitionOutcome outcome;
  outcome.start_s = 1;
  outcome.end_s = 6;
  outcome.metrics.score = 70;
  recorder.RepetitionDone(outcome);
  EXPECT_EQ(recorder.outbox().pending, 2);
  EXPECT_EQ(recorder.StatusText(), "outbox: 2 to send (since 2024-05-01T09:30:00+00:00)");
  EXPECT_TRUE(recorder.ScreenNotice(100).empty());  // a couple of rows is no news for the patient
  // The uplink sends them; the recorder sees it at its next read.
  std::vector<int64_t> sent;
  for (const OutboxRow& row : All(*store)) sent.push_back(row.seq);
  ASSERT_TRUE(store->DeleteFromOutbox(sent));
  recorder.Retry(StoreRecorder::kOutboxReadIntervalS * 3);
  EXPECT_EQ(recorder.outbox().pending, 0);
  EXPECT_EQ(recorder.StatusText(), "");
}

TEST_F(OutboxTest, TheRecorderSaysWhenTheOutboxIsFull) {
  auto store = SessionStore::Open(DbPath());
  ASSERT_TRUE(store);
  store->SetOutboxEncoder(FhirEncoder(), /*capacity=*/1);
  StoreRecorder recorder(&*store);
  recorder.WatchOutbox();
  recorder.SessionStarted(MakeSession());
  config::ProgramExercise exercise;
  exercise.entry.name = "abduction";
  recorder.ExerciseStarted(0, exercise, 120.0);
  recorder.RepetitionDone(RepetitionOutcome{});
  EXPECT_EQ(recorder.outbox().refused, 1);
  EXPECT_EQ(config::Messages::English()->Format(recorder.ScreenNotice(100)),
            "Results outbox full: new results stay on this unit");
  EXPECT_NE(recorder.StatusText().find(", 1 refused (full)"), std::string::npos)
      << recorder.StatusText();
}

}  // namespace
}  // namespace vt::daemon
