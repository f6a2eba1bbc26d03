// Store faults (issue #9, RELIABILITY.md "Faults"): disk full, a disk error, a read-only
// database and a lock held by another program, injected with SQLite's own mechanisms (a VFS over
// the default one that fails writes and syncs on demand, a second connection holding the write
// lock, a read-only bind mount). The service keeps running the session, shows and logs the
// fault, retries, and loses no repetition.
#include "daemon/core/store_fault.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <limits>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "config/message_catalogue.h"
#include "daemon/core/pending_writes.h"
#include "daemon/core/screen_scene.h"
#include "daemon/core/service.h"
#include "daemon/core/session_recorder.h"
#include "daemon/store/session_store.h"
#include "fault_vfs.h"
#include "render/png_io.h"
#include "service_fixture.h"
#include "stored_repetitions.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

// The store's notice as the screen says it in English, and in German.
std::string InEnglish(const config::MessageText& text) {
  return config::Messages::English()->Format(text);
}
std::string InGerman(const config::MessageText& text) {
  auto german = config::LoadMessagesFile(test::ConfigDir() + "/messages/de.toml");
  EXPECT_TRUE(german.ok()) << german.error().Message();
  return german.ok() ? (*german)->Format(text) : "";
}

fs::path Dir(const std::string& name) {
  return test::TempDir("store_fault_" + name + "_" + std::to_string(getpid()));
}

SessionRecord MakeSession() {
  SessionRecord session;
  session.patient_id = "patient-0042";
  session.program = "test";
  session.started = "2024-05-01T09:30:00+02:00";
  session.clock = ClockKind::kVirtual;
  return session;
}

RepetitionOutcome MakeOutcome(int index) {
  RepetitionOutcome outcome;
  outcome.index = index;
  outcome.start_s = 10.0 * index;
  outcome.end_s = 10.0 * index + 8;
  outcome.metrics.score = 50 + index;
  outcome.metrics.score_text = "Good!";
  return outcome;
}

config::ProgramExercise MakeExercise() {
  config::ProgramExercise exercise;
  exercise.entry.name = "shoulder-abduction-right";
  exercise.entry.demonstration = "demonstration.csv";
  return exercise;
}

using test_fixture::AllRepetitions;

TEST(StoreFault, NamesEachSqliteFailureAndRetriesOnlyThoseThatPass) {
  EXPECT_EQ(ClassifyStoreError(SQLITE_FULL), StoreFault::kDiskFull);
  EXPECT_EQ(ClassifyStoreError(SQLITE_IOERR_WRITE), StoreFault::kDiskError);
  EXPECT_EQ(ClassifyStoreError(SQLITE_IOERR_FSYNC), StoreFault::kDiskError);
  EXPECT_EQ(ClassifyStoreError(SQLITE_READONLY), StoreFault::kReadOnly);
  EXPECT_EQ(ClassifyStoreError(SQLITE_READONLY_DBMOVED), StoreFault::kReadOnly);
  EXPECT_EQ(ClassifyStoreError(SQLITE_CANTOPEN), StoreFault::kCannotOpen);
  EXPECT_EQ(ClassifyStoreError(SQLITE_BUSY), StoreFault::kBusy);
  EXPECT_EQ(ClassifyStoreError(SQLITE_LOCKED), StoreFault::kBusy);
  EXPECT_EQ(ClassifyStoreError(SQLITE_CONSTRAINT_CHECK), StoreFault::kRefused);
  EXPECT_EQ(ClassifyStoreError(SQLITE_OK), StoreFault::kRefused);
  for (StoreFault f : {StoreFault::kDiskFull, StoreFault::kReadOnly, StoreFault::kDiskError,
                       StoreFault::kCannotOpen, StoreFault::kBusy}) {
    EXPECT_TRUE(IsRetried(f));
    EXPECT_FALSE(StoreFaultText(f).empty());
  }
  EXPECT_FALSE(IsRetried(StoreFault::kNone));
  EXPECT_FALSE(IsRetried(StoreFault::kRefused));
  EXPECT_EQ(StoreFaultText(StoreFault::kDiskFull), "disk full");
}

TEST(PendingWrites, WritesWhatWaitedInOrderUnderTheRowIdsOfItsParents) {
  const FaultScope faults;
  const auto dir = Dir("pending");
  auto store = SessionStore::Open((dir / "s.db").string(), FaultVfs::kName);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  // A first session lands, so the waiting one's row id is not 1 by chance.
  ASSERT_TRUE(store->BeginSession(MakeSession()).ok());

  PendingWrites pending;
  FaultVfs::Set(SQLITE_FULL);
  ASSERT_TRUE(pending.Push({MakeSession(), 1, 0}));
  ExerciseRecord exercise;
  exercise.name = "abduction";
  exercise.demonstration = "demonstration.csv";
  ASSERT_TRUE(pending.Push({exercise, 2, 1}));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pending.Push({ToRecord(MakeOutcome(i), 0), 0, 2}));
  ASSERT_TRUE(pending.Push({EventRecord{0, 1.5, "state", "exercise"}, 0, 1}));
  ASSERT_TRUE(pending.Push(
      {SessionEnd{"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, "3 of 3"}, 0, 1}));

  const FlushResult failed = pending.Flush(&*store);
  EXPECT_EQ(failed.fault, StoreFault::kDiskFull);
  ASSERT_TRUE(failed.error.has_value());
  EXPECT_NE(failed.error->Message().find("full"), std::string::npos) << failed.error->Message();
  EXPECT_EQ(failed.written, 0);
  EXPECT_EQ(pending.size(), 7u);
  EXPECT_EQ(pending.RowId(1), 0);
  EXPECT_EQ(*store->IntegrityCheck(), "ok");

  FaultVfs::Clear();
  const FlushResult written = pending.Flush(&*store);
  EXPECT_EQ(written.fault, StoreFault::kNone);
  EXPECT_EQ(written.written, 7);
  EXPECT_EQ(written.dropped, 0);
  EXPECT_TRUE(pending.empty());
  // Written once each: a second flush has nothing left to write.
  EXPECT_EQ(pending.Flush(&*store).written, 0);

  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_EQ(sessions->size(), 2u);
  const int64_t session_id = pending.RowId(1);
  EXPECT_EQ(session_id, (*sessions)[1].id);
  ASSERT_TRUE((*sessions)[1].end.has_value());
  auto exercises = store->Exercises(session_id);
  ASSERT_TRUE(exercises.ok());
  ASSERT_EQ(exercises->size(), 1u);
  EXPECT_EQ(exercises->front().id, pending.RowId(2));
  auto reps = store->Repetitions(exercises->front().id);
  ASSERT_TRUE(reps.ok());
  ASSERT_EQ(reps->size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ((*reps)[i].record.index, i);
    EXPECT_EQ((*reps)[i].record.metrics.score, 50 + i);
  }
  auto events = store->Events(session_id);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 1u);
  EXPECT_EQ(events->front().record.detail, "exercise");
}

TEST(PendingWrites, DropsARefusedRecordAndWhatRefersToItAndGoesOn) {
  const auto dir = Dir("refused");
  auto store = SessionStore::Open((dir / "s.db").string());
  ASSERT_TRUE(store.ok()) << store.error().Message();
  PendingWrites pending;
  ASSERT_TRUE(pending.Push({MakeSession(), 1, 0}));
  ExerciseRecord exercise;
  exercise.name = "abduction";
  ASSERT_TRUE(pending.Push({exercise, 2, 1}));
  RepetitionRecord bad = ToRecord(MakeOutcome(0), 0);
  bad.start_s = std::numeric_limits<double>::quiet_NaN();  // NULL: start_s is NOT NULL
  ASSERT_TRUE(pending.Push({bad, 0, 2}));
  ASSERT_TRUE(pending.Push({ToRecord(MakeOutcome(1), 0), 0, 2}));
  ASSERT_TRUE(pending.Push({ToRecord(MakeOutcome(2), 0), 0, 99}));  // a parent never recorded
  const FlushResult result = pending.Flush(&*store);
  EXPECT_EQ(result.fault, StoreFault::kNone);
  EXPECT_EQ(result.written, 3);
  EXPECT_EQ(result.dropped, 2);
  ASSERT_EQ(result.refused.size(), 1u);
  EXPECT_TRUE(pending.empty());
  const auto reps = AllRepetitions(&*store);
  ASSERT_EQ(reps.size(), 1u);
  EXPECT_EQ(reps[0].record.index, 1);
}

TEST(PendingWrites, RefusesAWritePastItsCapacity) {
  PendingWrites pending(2);
  EXPECT_TRUE(pending.Push({MakeSession(), 1, 0}));
  EXPECT_TRUE(pending.Push({EventRecord{}, 0, 1}));
  EXPECT_FALSE(pending.Push({EventRecord{}, 0, 1}));
  EXPECT_EQ(pending.size(), 2u);
}

TEST(StoreRecorder, KeepsWhatTheFullDiskRefusedAndWritesItLateInOrder) {
  const FaultScope faults;
  const auto dir = Dir("recorder");
  auto store = SessionStore::Open((dir / "s.db").string(), FaultVfs::kName);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  StoreRecorder recorder(&*store);
  testing::internal::CaptureStderr();
  recorder.SessionStarted(MakeSession());
  recorder.ExerciseStarted(0, MakeExercise(), 80.0);
  recorder.RepetitionDone(MakeOutcome(0));
  EXPECT_EQ(recorder.fault(), StoreFault::kNone);

  // The disk fills before the exercise's second repetition.
  FaultVfs::Set(SQLITE_FULL);
  recorder.Retry(20.0);
  recorder.RepetitionDone(MakeOutcome(1));
  EXPECT_EQ(recorder.fault(), StoreFault::kDiskFull);
  EXPECT_EQ(recorder.pending(), 1u);
  EXPECT_EQ(InEnglish(recorder.ScreenNotice(20.0)), "Results not saved yet: disk full");
  EXPECT_EQ(InGerman(recorder.ScreenNotice(20.0)),
            "Ergebnisse noch nicht gespeichert: Speicher voll");
  EXPECT_EQ(recorder.StatusText(), "results not saved: disk full (1 waiting)");
  // A second exercise begins while the disk is full: its repetitions wait behind it.
  recorder.ExerciseStarted(1, MakeExercise(), 80.0);
  recorder.RepetitionDone(MakeOutcome(0));
  recorder.Event(21.0, "state", "rest -> exercise");
  EXPECT_EQ(recorder.pending(), 4u);
  // Retries on its schedule, each failing while the disk stays full.
  const int injected = FaultVfs::injected();
  recorder.Retry(21.5);  // too soon: no try
  EXPECT_EQ(FaultVfs::injected(), injected);
  for (double t = 22.0; t <= 80.0; t += 1.0) recorder.Retry(t);
  EXPECT_GT(FaultVfs::injected(), injected);
  EXPECT_GE(recorder.failed_tries(), 20);
  EXPECT_EQ(recorder.pending(), 4u);

  // Room again: the next retry writes all four, in order, under the right rows.
  FaultVfs::Clear();
  recorder.Retry(82.0);
  EXPECT_EQ(recorder.fault(), StoreFault::kNone);
  EXPECT_EQ(recorder.pending(), 0u);
  EXPECT_EQ(recorder.written_late(), 4);
  EXPECT_EQ(recorder.lost(), 0);
  EXPECT_EQ(InEnglish(recorder.ScreenNotice(83.0)), "All results saved");
  EXPECT_EQ(InGerman(recorder.ScreenNotice(83.0)), "Alle Ergebnisse gespeichert");
  EXPECT_TRUE(recorder.ScreenNotice(82.0 + StoreRecorder::kSavedNoticeS + 1).empty());
  EXPECT_EQ(recorder.StatusText(), "");
  recorder.SessionEnded({"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, "3 of 3"});
  const std::string journal = testing::internal::GetCapturedStderr();

  // The journal: the fault once, then at most one line every kJournalIntervalS, then its end.
  auto count = [&](const std::string& what) {
    int n = 0;
    for (size_t at = journal.find(what); at != std::string::npos; at = journal.find(what, at + 1)) {
      ++n;
    }
    return n;
  };
  EXPECT_EQ(count("results not saved (disk full)"), 1) << journal;
  EXPECT_LE(count("results still not saved (disk full)"), 2) << journal;
  EXPECT_EQ(count("results saved again: 4 record(s) written late"), 1) << journal;

  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_EQ(sessions->size(), 1u);
  ASSERT_TRUE(sessions->front().end.has_value());
  auto exercises = store->Exercises(sessions->front().id);
  ASSERT_TRUE(exercises.ok());
  ASSERT_EQ(exercises->size(), 2u);
  auto first = store->Repetitions((*exercises)[0].id);
  auto second = store->Repetitions((*exercises)[1].id);
  ASSERT_TRUE(first.ok() && second.ok());
  ASSERT_EQ(first->size(), 2u);
  EXPECT_EQ((*first)[0].record.index, 0);
  EXPECT_EQ((*first)[1].record.index, 1);
  ASSERT_EQ(second->size(), 1u);
  auto events = store->Events(sessions->front().id);
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 1u);
  EXPECT_EQ(events->front().record.time_s, 21.0);
  EXPECT_EQ(*store->IntegrityCheck(), "ok");
}

TEST(StoreRecorder, PastItsCapacityDropsNewRecordsAndSaysWhatShutdownCouldNotSave) {
  const FaultScope faults;
  const auto dir = Dir("capacity");
  auto store = SessionStore::Open((dir / "s.db").string(), FaultVfs::kName);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  StoreRecorder recorder(&*store, StoreWriting::kInline, /*capacity=*/3);
  recorder.SessionStarted(MakeSession());
  testing::internal::CaptureStderr();
  FaultVfs::Set(SQLITE_IOERR_WRITE);
  for (int i = 0; i < 5; ++i) recorder.Event(i, "button", "start " + std::to_string(i));
  EXPECT_EQ(recorder.fault(), StoreFault::kDiskError);
  EXPECT_EQ(recorder.pending(), 3u);
  EXPECT_EQ(recorder.lost(), 2);
  // Were the service to stop now, it would say what it could not save.
  EXPECT_EQ(recorder.FlushAtShutdown(), 3u);
  FaultVfs::Clear();
  recorder.Retry(10);
  const std::string journal = testing::internal::GetCapturedStderr();
  EXPECT_NE(journal.find("3 records already wait to be saved: newer ones are dropped"),
            std::string::npos)
      << journal;
  EXPECT_NE(journal.find("3 record(s) could not be saved (disk error)"), std::string::npos)
      << journal;
  EXPECT_EQ(recorder.pending(), 0u);
  auto events = store->Events(recorder.session_id());
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 3u);
  EXPECT_EQ(events->back().record.detail, "start 2");
}

// Polls `done` every 5 ms for up to 10 s: how a test waits for the writer thread.
template <typename Done>
bool WaitFor(Done done) {
  for (int i = 0; i < 2000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

// The real clock's recorder: a disk that takes its time to sync keeps no caller waiting, and
// every record lands in order once it is done.
TEST(StoreRecorder, InTheBackgroundASlowDiskKeepsNoCallerWaiting) {
  const FaultScope faults;
  const auto dir = Dir("background_slow");
  auto store = SessionStore::Open((dir / "s.db").string(), FaultVfs::kName);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  StoreRecorder recorder(&*store, StoreWriting::kBackground);
  recorder.SessionStarted(MakeSession());
  recorder.ExerciseStarted(0, MakeExercise(), 80.0);

  FaultVfs::HoldSyncs();
  // Run where a call stuck behind the disk shows (and is let go below, so nothing hangs).
  auto calls = std::async(std::launch::async, [&] {
    for (int i = 0; i < 5; ++i) recorder.RepetitionDone(MakeOutcome(i));
    recorder.Event(3.0, "button", "stop");
  });
  const bool returned = calls.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  const bool disk_busy = WaitFor([] { return FaultVfs::SyncWaiting(); });
  const size_t waiting_while_busy = recorder.pending();
  FaultVfs::LetSyncsGo();
  calls.wait();
  ASSERT_TRUE(returned) << "a record waited for the disk";
  EXPECT_TRUE(disk_busy) << "no write reached the disk";
  EXPECT_GE(waiting_while_busy, 1u);

  EXPECT_EQ(recorder.FlushAtShutdown(), 0u);
  EXPECT_EQ(recorder.fault(), StoreFault::kNone);
  EXPECT_EQ(recorder.lost(), 0);
  const auto repetitions = AllRepetitions(&*store);
  ASSERT_EQ(repetitions.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(repetitions[i].record.index, i);
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_EQ(sessions->size(), 1u);
  auto events = store->Events(sessions->front().id);
  ASSERT_TRUE(events.ok());
  EXPECT_EQ(events->size(), 1u);
  EXPECT_EQ(*store->IntegrityCheck(), "ok");
}

// The same retries as inline (above), made by the writer thread.
TEST(StoreRecorder, InTheBackgroundAFullDiskIsRetriedAndNothingIsLost) {
  const FaultScope faults;
  const auto dir = Dir("background_full");
  auto store = SessionStore::Open((dir / "s.db").string(), FaultVfs::kName);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  StoreRecorder recorder(&*store, StoreWriting::kBackground);
  testing::internal::CaptureStderr();
  recorder.SessionStarted(MakeSession());
  recorder.ExerciseStarted(0, MakeExercise(), 80.0);
  ASSERT_TRUE(WaitFor([&] { return recorder.pending() == 0 && recorder.session_id() != 0; }));
  FaultVfs::Set(SQLITE_FULL);
  for (int i = 0; i < 3; ++i) recorder.RepetitionDone(MakeOutcome(i));
  EXPECT_TRUE(WaitFor([&] { return recorder.fault() == StoreFault::kDiskFull; }));
  EXPECT_EQ(recorder.pending(), 3u);
  EXPECT_EQ(InEnglish(recorder.ScreenNotice(10.0)), "Results not saved yet: disk full");

  FaultVfs::Clear();
  double now = 10.0;
  EXPECT_TRUE(WaitFor([&] {
    recorder.Retry(now += StoreRecorder::kRetryIntervalS);
    return recorder.pending() == 0 && recorder.fault() == StoreFault::kNone;
  }));
  recorder.SessionEnded({"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, "3 of 3"});
  EXPECT_EQ(recorder.FlushAtShutdown(), 0u);
  const std::string journal = testing::internal::GetCapturedStderr();
  EXPECT_NE(journal.find("results saved again: 3 record(s) written late"), std::string::npos)
      << journal;
  EXPECT_EQ(recorder.written_late(), 3);
  EXPECT_EQ(recorder.lost(), 0);
  EXPECT_EQ(AllRepetitions(&*store).size(), 3u);
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_EQ(sessions->size(), 1u);
  EXPECT_TRUE(sessions->front().end.has_value());
}

TEST(StoreRecorder, WaitsOutAnotherProgramsLock) {
  const auto dir = Dir("busy");
  const std::string path = (dir / "s.db").string();
  auto store = SessionStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.error().Message();
  StoreRecorder recorder(&*store);
  recorder.SessionStarted(MakeSession());
  ASSERT_NE(recorder.session_id(), 0);

  // Another program (the report tool, a backup) holds the write lock past the busy timeout.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  testing::internal::CaptureStderr();
  recorder.Event(1.0, "button", "stop");
  EXPECT_EQ(recorder.fault(), StoreFault::kBusy);
  EXPECT_EQ(recorder.pending(), 1u);
  ASSERT_EQ(sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  recorder.Retry(4.0);
  const std::string journal = testing::internal::GetCapturedStderr();
  EXPECT_NE(journal.find("results not saved (database busy)"), std::string::npos) << journal;
  EXPECT_EQ(recorder.pending(), 0u);
  EXPECT_EQ(recorder.written_late(), 1);
  auto events = store->Events(recorder.session_id());
  ASSERT_TRUE(events.ok());
  ASSERT_EQ(events->size(), 1u);
}

TEST(StoreFaultScreen, ShowsTheStoresLineOnEveryScreen) {
  const auto dir = Dir("screen");
  const ServiceOptions options =
      test_fixture::VirtualService(dir, test_fixture::ShippedProgram(), 1);
  Service service(options, nullptr);
  const render::Scene plain =
      BuildScreenScene(service.session(), {}, render::FigureLayout::kSideBySide, 16.0 / 9);
  const render::Scene noted = BuildScreenScene(
      service.session(), {}, render::FigureLayout::kSideBySide, 16.0 / 9,
      {config::MessageId::kStoreNotSaved, {{"reason", config::MessageId::kStoreDiskFull}}});
  ASSERT_EQ(noted.texts.size(), plain.texts.size() + 1);
  const render::TextDrawable& line = noted.texts.back();
  EXPECT_EQ(line.text, "Results not saved yet: disk full");
  EXPECT_GT(line.panel.a, 0.0f);
  EXPECT_DOUBLE_EQ(line.y, kStoreNoticeY);
}

// The service on the virtual clock with a simulated patient: 8 repetitions.
std::string QuickSession() {
  return "[loop]\nrate_hz = 30\n"
         "[session]\ncountdown_s = 0\nrest_s = 1\ndone_s = 600\nauto_start = true\n"
         "[body_source]\nkind = \"simulated\"\npatient = \"" +
         vt::test::ConfigDir() + "/patients/healthy.toml\"\n" +
         test_fixture::ShippedProgram(
             "amplitude = 0.9\nhold_s = 0.5\nwait_s = 0.5\nspeed = 2\nrepetitions = 8\n");
}

// What a session left in the store, to compare a run with a fault against one without.
struct StoredRun {
  std::vector<Stored<RepetitionRecord>> repetitions;
  std::vector<Stored<EventRecord>> events;
  std::vector<StoredSession> sessions;
  int64_t exercise_id = 0;
};

StoredRun ReadRun(const std::string& path) {
  StoredRun run;
  auto store = SessionStore::Open(path);
  EXPECT_TRUE(store.ok());
  if (!store.ok()) return run;
  EXPECT_EQ(*store->IntegrityCheck(), "ok");
  run.sessions = *store->Sessions();
  if (run.sessions.empty()) return run;
  auto exercises = store->Exercises(run.sessions.front().id);
  if (exercises.ok() && !exercises->empty()) run.exercise_id = exercises->front().id;
  run.repetitions = AllRepetitions(&*store);
  run.events = *store->Events(run.sessions.front().id);
  return run;
}

// QuickSession run until its session ended, with no fault: what it stored and the ticks it
// took. Run once for every case (the virtual clock makes it the same each time).
struct ReferenceRun {
  StoredRun stored;
  int64_t session_ticks = 0;
};
const ReferenceRun& Reference() {
  static const ReferenceRun reference = [] {
    ReferenceRun run;
    const ServiceOptions options =
        test_fixture::VirtualService(Dir("reference"), QuickSession(), 30 * 600);
    Service service(options, nullptr);
    while (service.session().sessions_ended() == 0 && service.Step()) {
    }
    run.stored = ReadRun(options.db_path);
    run.session_ticks = service.ticks();
    return run;
  }();
  return reference;
}

struct FaultCase {
  const char* name;
  int write_code;
  int sync_code;
  StoreFault fault;
  const char* words;
};
void PrintTo(const FaultCase& c, std::ostream* out) { *out << c.name; }

class ServiceStoreFault : public testing::TestWithParam<FaultCase> {};

// The fault comes at a quarter of the session and goes at 60 % of it: the session runs on, the
// screen, STATUS= and the journal say so, the retry after it writes every waiting record before
// the session ends, and the store ends as a run without the fault left it.
TEST_P(ServiceStoreFault, KeepsTheSessionRunningShowsTheFaultAndLosesNoRepetition) {
  const FaultCase& c = GetParam();
  const FaultScope faults;
  const auto dir = Dir(std::string("service_") + c.name);
  const StoredRun& reference = Reference().stored;
  const int64_t session_ticks = Reference().session_ticks;
  ASSERT_EQ(reference.repetitions.size(), 8u);

  ServiceOptions options = test_fixture::VirtualService(dir, QuickSession(), session_ticks + 30);
  options.store_vfs = FaultVfs::kName;
  Service service(options, nullptr);
  const int64_t fault_from = session_ticks / 4;
  const int64_t fault_to = session_ticks * 6 / 10;
  // Two retry intervals and a tick after the fault ends, every record is in.
  const int64_t saved_by =
      fault_to + static_cast<int64_t>(30 * 2 * StoreRecorder::kRetryIntervalS) + 1;
  ASSERT_LT(saved_by, session_ticks);
  testing::internal::CaptureStderr();
  bool seen = false, shown = false, in_status = false;
  size_t most_waiting = 0;
  while (service.ticks() < options.max_ticks) {
    if (service.ticks() == fault_from) FaultVfs::Set(c.write_code, c.sync_code);
    if (service.ticks() == fault_to) {
      // The loop went on: the session is still running, on its own.
      EXPECT_TRUE(service.session().in_session());
      FaultVfs::Clear();
    }
    service.Step();
    const StoreRecorder& recorder = service.recorder();
    seen = seen || recorder.fault() != StoreFault::kNone;
    if (seen && service.ticks() < fault_to) {
      // From the first write it refused until the fault ends, the fault stays.
      EXPECT_EQ(recorder.fault(), c.fault);
      shown =
          shown || InEnglish(recorder.ScreenNotice(static_cast<double>(service.ticks()) / 30)) ==
                       std::string("Results not saved yet: ") + c.words;
      in_status = in_status || service.status_text().find(std::string("results not saved: ") +
                                                          c.words) != std::string::npos;
      most_waiting = std::max(most_waiting, recorder.pending());
    }
    if (service.ticks() == saved_by) {
      EXPECT_TRUE(service.session().in_session());
      EXPECT_EQ(recorder.fault(), StoreFault::kNone);
      EXPECT_EQ(recorder.pending(), 0u);
    }
  }
  service.Run();
  const std::string journal = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(seen);
  EXPECT_TRUE(shown);
  EXPECT_TRUE(in_status) << service.status_text();
  EXPECT_GE(most_waiting, 2u);  // at least a repetition and a state change waited
  EXPECT_EQ(service.recorder().lost(), 0);
  EXPECT_GE(service.recorder().written_late(), static_cast<int64_t>(most_waiting));
  EXPECT_NE(journal.find(std::string("results not saved (") + c.words + ")"), std::string::npos)
      << journal;
  EXPECT_NE(
      journal.find("results saved again: " + std::to_string(service.recorder().written_late()) +
                   " record(s) written late"),
      std::string::npos)
      << journal;

  const StoredRun faulty = ReadRun(options.db_path);
  ASSERT_EQ(faulty.sessions.size(), 1u);
  ASSERT_TRUE(faulty.sessions.front().end.has_value());
  EXPECT_EQ(faulty.sessions.front().end->status, SessionStatus::kCompleted);
  ASSERT_EQ(faulty.repetitions.size(), reference.repetitions.size());
  for (size_t i = 0; i < faulty.repetitions.size(); ++i) {
    const RepetitionRecord& a = faulty.repetitions[i].record;
    const RepetitionRecord& b = reference.repetitions[i].record;
    EXPECT_EQ(a.exercise_id, faulty.exercise_id);
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.start_s, b.start_s);
    EXPECT_EQ(a.end_s, b.end_s);
    EXPECT_EQ(a.metrics.score, b.metrics.score);
    EXPECT_EQ(a.metrics.trajectory_m, b.metrics.trajectory_m);
    EXPECT_EQ(a.adaptation, b.adaptation);
  }
  ASSERT_EQ(faulty.events.size(), reference.events.size());
  for (size_t i = 0; i < faulty.events.size(); ++i) {
    EXPECT_EQ(faulty.events[i].record.time_s, reference.events[i].record.time_s);
    EXPECT_EQ(faulty.events[i].record.detail, reference.events[i].record.detail);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ServiceStoreFault,
    testing::Values(
        FaultCase{"DiskFull", SQLITE_FULL, 0, StoreFault::kDiskFull, "disk full"},
        FaultCase{"DiskError", SQLITE_IOERR_WRITE, SQLITE_IOERR_FSYNC, StoreFault::kDiskError,
                  "disk error"},
        FaultCase{"FailedSync", 0, SQLITE_IOERR_FSYNC, StoreFault::kDiskError, "disk error"},
        FaultCase{"ReadOnly", SQLITE_READONLY, 0, StoreFault::kReadOnly, "storage is read-only"}),
    [](const testing::TestParamInfo<FaultCase>& test_info) {
      return std::string(test_info.param.name);
    });

// Pixels of `image` in rows [top, bottom) that are white: the panels behind the lines of text
// (the instruction's reaches into the notice's band), nothing else on the light blue-grey
// background.
int WhitePixels(const render::Image& image, int top, int bottom) {
  int n = 0;
  for (int y = top; y < bottom; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.Pixel(x, y);
      n += p[0] >= 250 && p[1] >= 250 && p[2] >= 250 ? 1 : 0;
    }
  }
  return n;
}

TEST(StoreFaultScreen, TheKioskShowsTheFaultWhileItLasts) {
  const FaultScope faults;
  const auto dir = Dir("kiosk");
  ServiceOptions options = test_fixture::VirtualService(
      dir,
      QuickSession() +
          "[render]\nsink = \"png\"\npng_dir = \"frames\"\nwidth = 320\nheight = 180\n"
          "samples = 0\nevery_n_ticks = 15\n" + test_fixture::ShippedBodies(),
      30 * 30);
  options.store_vfs = FaultVfs::kName;
  Service service(options, nullptr);
  ASSERT_NE(service.display(), nullptr);
  int64_t before_frame = -1, fault_frame = -1;
  while (service.ticks() < options.max_ticks) {
    if (service.ticks() == 30 * 10) FaultVfs::Set(SQLITE_FULL);
    const int64_t shown = service.display()->frames_shown();
    service.Step();
    if (service.display()->frames_shown() == shown) continue;
    if (service.ticks() < 30 * 10) before_frame = shown;
    if (service.recorder().fault() == StoreFault::kDiskFull && service.ticks() > 30 * 12) {
      fault_frame = shown;
    }
  }
  FaultVfs::Clear();
  service.Run();
  ASSERT_GE(before_frame, 0);
  ASSERT_GE(fault_frame, 0);
  auto frame = [&](int64_t index) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame_%05lld.png", static_cast<long long>(index));
    auto image = render::ReadPng((dir / name).string());
    EXPECT_TRUE(image.ok()) << name;
    return image.ok() ? *image : render::Image{};
  };
  const render::Image before = frame(before_frame);
  const render::Image during = frame(fault_frame);
  ASSERT_EQ(during.height, 180);
  // The notice's band, a little larger than its line.
  const int top = static_cast<int>(kStoreNoticeY * 180) - 3;
  const int bottom = static_cast<int>((kStoreNoticeY + kStoreNoticeHeight) * 180) + 4;
  const int white_before = WhitePixels(before, top, bottom);
  const int white_during = WhitePixels(during, top, bottom);
  EXPECT_GT(white_during, white_before + 200) << white_before << " before, " << white_during;
}

// A read-only bind mount over the database's folder: the start fails with EX_CANTCREAT naming
// the database (systemd restarts the unit). A mount with the database open for writing cannot be
// made read-only (the kernel answers "busy"), so mid-session the VFS above stands in for it.
TEST(StoreFaultMount, AReadOnlyDatabaseFolderAtStartIsACleanRefusal) {
  const auto dir = Dir("mount");
  const fs::path folder = dir / "state";
  fs::create_directories(folder);
  {
    auto store = SessionStore::Open((folder / "s.db").string());
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE(store->BeginSession(MakeSession()).ok());
  }
  if (mount(folder.c_str(), folder.c_str(), nullptr, MS_BIND, nullptr) != 0) {
    GTEST_SKIP() << "no bind mount here (needs CAP_SYS_ADMIN): " << std::strerror(errno);
  }
  struct Unmount {
    fs::path folder;
    ~Unmount() { umount(folder.c_str()); }
  } unmount{folder};
  ASSERT_EQ(mount(nullptr, folder.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);
  ServiceOptions options = test_fixture::VirtualService(dir, test_fixture::ShippedProgram(), 1);
  options.db_path = (folder / "s.db").string();
  try {
    Service service(options, nullptr);
    FAIL() << "the service started on a read-only database";
  } catch (const StartupError& e) {
    EXPECT_EQ(e.exit_status(), kExitCantCreate);
    EXPECT_NE(std::string(e.what()).find(options.db_path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vt::daemon
