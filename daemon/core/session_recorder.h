// Where a session's results go as they happen. The session state machine talks to this small
// interface, so it is tested without a database; StoreRecorder writes to the SQLite store, each
// completed repetition in its own transaction, and never throws. A write the store cannot take
// now (disk full, read-only, a disk error, a lock held too long) is kept in memory, in order, and
// retried every kRetryIntervalS and when the session ends; the fault is in the journal
// (throttled), on the kiosk's screen and in STATUS= until every kept record is written
// (RELIABILITY.md, "Faults").
//
// On the real clock the writes run on a thread of the recorder's own (StoreWriting::kBackground):
// each commit waits for the disk (synchronous = FULL), which took 830 ms once on a VM's disk and
// can on an SD card, and the loop must keep its rate meanwhile. On the virtual clock they run in
// the caller (kInline), so that a run is the same every time.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "config/daemon_config.h"
#include "config/message_text.h"
#include "daemon/core/exercise_runner.h"
#include "daemon/core/pending_writes.h"
#include "daemon/core/store_fault.h"
#include "daemon/store/records.h"
#include "daemon/store/session_store.h"

namespace vt::daemon {

class SessionRecorder {
 public:
  virtual ~SessionRecorder() = default;
  virtual void SessionStarted(const SessionRecord& session) = 0;
  // `target_rom_deg`: the therapist's peak shoulder elevation at the prescribed amplitude, as the
  // loop prepared the exercise (ExerciseRunner::prescribed_target_rom_deg), NaN when unknown.
  virtual void ExerciseStarted(int index, const config::ProgramExercise& exercise,
                               double target_rom_deg) = 0;
  virtual void RepetitionDone(const RepetitionOutcome& outcome) = 0;
  virtual void Event(double time_s, std::string_view kind, std::string_view detail) = 0;
  virtual void SessionEnded(const SessionEnd& end) = 0;
};

// The store's record of an outcome: parameters, every metric, the target range of motion, each
// constraint check and each adaptation change.
RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id);

// Who writes to the store: the thread that records (kInline), or the recorder's own thread.
enum class StoreWriting { kInline, kBackground };

class StoreRecorder : public SessionRecorder {
 public:
  // Seconds between two tries while records wait.
  static constexpr double kRetryIntervalS = 2.0;
  // Seconds between two journal lines about the same lasting fault (its first line, a change
  // of fault and its end are written at once).
  static constexpr double kJournalIntervalS = 30.0;
  // Seconds the screen says the results were saved after a fault ended.
  static constexpr double kSavedNoticeS = 5.0;

  // `store` must outlive the recorder, and nothing else may use it while a background recorder
  // lives (the writer thread owns it until FlushAtShutdown). `capacity`: records kept at most
  // while the store fails; past it a new record is dropped (counted in lost(), said in the
  // journal).
  explicit StoreRecorder(SessionStore* store, StoreWriting writing = StoreWriting::kInline,
                         size_t capacity = PendingWrites::kDefaultCapacity);
  ~StoreRecorder() override;
  StoreRecorder(const StoreRecorder&) = delete;
  StoreRecorder& operator=(const StoreRecorder&) = delete;

  void SessionStarted(const SessionRecord& session) override;
  void ExerciseStarted(int index, const config::ProgramExercise& exercise,
                       double target_rom_deg) override;
  void RepetitionDone(const RepetitionOutcome& outcome) override;
  void Event(double time_s, std::string_view kind, std::string_view detail) override;
  void SessionEnded(const SessionEnd& end) override;

  // Called every tick with the session's clock (seconds): tries the waiting records again once
  // kRetryIntervalS has passed since the last try; re-reads the outbox's counts every
  // kOutboxReadIntervalS when it is watched.
  void Retry(double now_s);

  // Seconds between two reads of the outbox's counts (the uplink empties it meanwhile).
  static constexpr double kOutboxReadIntervalS = 10.0;
  // Rows waiting to be sent from which the kiosk says so: about a day of results.
  static constexpr int64_t kOutboxScreenRows = 200;
  // From now on the recorder reads the store's outbox counts (SessionStore::Outbox) after each
  // write and every kOutboxReadIntervalS, for ScreenNotice and StatusText. For a store with an
  // outbox encoder (the uplink is enabled).
  void WatchOutbox();
  // The outbox as last read (zeros when not watched).
  OutboxCounts outbox() const;
  // The last try, as the service stops: writes what it can (a background recorder's thread
  // finishes its writes and ends) and says in the journal how many records could not be saved.
  // Returns that number (0: everything is in the store). Later records are written inline.
  size_t FlushAtShutdown();

  // What follows is as of the last write, which a background recorder may still be making.
  // Why records wait (kNone: every record so far is in the store, or was dropped).
  StoreFault fault() const;
  // Records not in the store yet: waiting for a retry, or for the writer thread.
  size_t pending() const;
  // Records written after having waited, since the recorder was made.
  int64_t written_late() const;
  // Records never stored: refused by the store, or dropped past the capacity.
  int64_t lost() const;
  // Tries that failed with a retried fault.
  int64_t failed_tries() const;
  // The store's row id of the session in progress (0 outside one, or while its row waits).
  int64_t session_id() const;

  // The kiosk's line about the results at `now_s`, for the screen to say in its language (in
  // English: "Results not saved yet: disk full"): kStoreNotSaved with the fault's message while
  // records wait, kStoreAllSaved for kSavedNoticeS after; else, with a watched outbox,
  // kOutboxFull once it refused any, or kOutboxWaiting with the count from kOutboxScreenRows;
  // empty otherwise.
  config::MessageText ScreenNotice(double now_s) const;
  // The part of STATUS= about the store: "results not saved: disk full (12 waiting)" while
  // records wait; with a watched outbox "outbox: 12 to send (since <created>)", and ", 3 refused
  // (full)" when it refused any; empty when none of these applies.
  std::string StatusText() const;

 private:
  // Queues `write` and, unless records already wait (their retry comes on its schedule), or
  // when `now` is set, has what waits written. `ends_session`: `write` is the session's end.
  void Record(PendingWrite write, bool now, bool ends_session = false);
  // Writes now (inline) or wakes the writer thread.
  void RequestFlush();
  // Writes what waits and keeps the fault's state, the counts and the journal up to date. Runs
  // on the writer thread (background) or the caller's; takes mutex_ itself, and not while the
  // store writes.
  void Flush();
  // The writer thread: a Flush per request until stopping_, then a last one.
  void WriteInBackground();
  // Ends the writer thread after its last Flush (nothing when there is none).
  void StopWriter();
  int64_t CurrentSessionKey() const;
  // Called with mutex_ held.
  void Journal(const std::string& line);
  void DropPastCapacity();
  // Records not in the store yet: those Flush holds and those since (what pending() says).
  size_t WaitingLocked() const;
  void UpdateAfterFlush(const FlushResult& result, StoreFault before, size_t still_waiting);

  SessionStore* store_;
  // Touched only by whoever runs Flush (one thread at a time: the writer thread, or the caller).
  PendingWrites pending_;
  // The caller's: keys of the rows in progress.
  int64_t next_key_ = 1;
  int64_t exercise_key_ = 0;

  // Everything below is shared with the writer thread, under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::thread writer_;
  bool flush_requested_ = false;
  bool stopping_ = false;
  // Records made since the last Flush took them into pending_.
  std::vector<PendingWrite> inbox_;
  // pending_.size() as of the last change Flush made to it: records taken in, or written.
  size_t queued_ = 0;
  int64_t session_key_ = 0;
  int64_t session_row_id_ = 0;
  // The session's clock as last seen (Retry, Event), seconds.
  double now_s_ = 0;
  double last_try_s_ = 0;
  StoreFault fault_ = StoreFault::kNone;
  double fault_since_s_ = 0;
  double last_journal_s_ = -1e9;
  double saved_at_s_ = -1e9;
  int64_t late_this_fault_ = 0;
  int64_t written_late_ = 0;
  int64_t lost_ = 0;
  int64_t dropped_past_capacity_ = 0;
  int64_t failed_tries_ = 0;
  bool watch_outbox_ = false;
  double last_outbox_read_s_ = -1e9;
  OutboxCounts outbox_;
  // Set when a session ends, cleared when the next starts: the row ids of its keys may be
  // forgotten once nothing waits (PendingWrites::ForgetKeys).
  bool session_over_ = false;
};

}  // namespace vt::daemon
