// Where a session's results go as they happen. The session state machine talks to this small
// interface, so it is tested without a database; StoreRecorder writes to the SQLite store, each
// completed repetition in its own transaction, and never throws. A write the store cannot take
// now (disk full, read-only, a disk error, a lock held too long) is kept in memory, in order, and
// retried every kRetryIntervalS and when the session ends; the fault is in the journal
// (throttled), on the kiosk's screen and in STATUS= until every kept record is written
// (RELIABILITY.md, "Faults").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "config/daemon_config.h"
#include "daemon/core/exercise_runner.h"
#include "daemon/core/pending_writes.h"
#include "daemon/core/session_records.h"
#include "daemon/core/session_store.h"
#include "daemon/core/store_fault.h"

namespace vt::daemon {

class SessionRecorder {
 public:
  virtual ~SessionRecorder() = default;
  virtual void SessionStarted(const SessionRecord& session) = 0;
  virtual void ExerciseStarted(int index, const config::ProgramExercise& exercise) = 0;
  virtual void RepetitionDone(const RepetitionOutcome& outcome) = 0;
  virtual void Event(double time_s, std::string_view kind, std::string_view detail) = 0;
  virtual void SessionEnded(const SessionEnd& end) = 0;
};

// The store's record of an outcome: parameters, every metric, the violations as JSON, the
// adaptation's log.
RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id);

class StoreRecorder : public SessionRecorder {
 public:
  // Seconds between two tries while records wait.
  static constexpr double kRetryIntervalS = 2.0;
  // Seconds between two journal lines about the same lasting fault (its first line, a change
  // of fault and its end are written at once).
  static constexpr double kJournalIntervalS = 30.0;
  // Seconds the screen says the results were saved after a fault ended.
  static constexpr double kSavedNoticeS = 5.0;

  // `store` must outlive the recorder. `capacity`: records kept at most while the store fails;
  // past it a new record is dropped (counted in lost(), said in the journal).
  explicit StoreRecorder(SessionStore* store, size_t capacity = PendingWrites::kDefaultCapacity)
      : store_(store), pending_(capacity) {}

  void SessionStarted(const SessionRecord& session) override;
  void ExerciseStarted(int index, const config::ProgramExercise& exercise) override;
  void RepetitionDone(const RepetitionOutcome& outcome) override;
  void Event(double time_s, std::string_view kind, std::string_view detail) override;
  void SessionEnded(const SessionEnd& end) override;

  // Called every tick with the session's clock (seconds): tries the waiting records again once
  // kRetryIntervalS has passed since the last try. Nothing to do while none waits.
  void Retry(double now_s);
  // The last try, as the service stops: writes what it can and says in the journal how many
  // records could not be saved. Returns that number (0: everything is in the store).
  size_t FlushAtShutdown();

  // Why records wait (kNone: every record so far is in the store, or was dropped).
  StoreFault fault() const { return fault_; }
  // Records waiting in memory.
  size_t pending() const { return pending_.size(); }
  // Records written after having waited, since the recorder was made.
  int64_t written_late() const { return written_late_; }
  // Records never stored: refused by the store, or dropped past the capacity.
  int64_t lost() const { return lost_; }
  // Tries that failed with a retried fault.
  int64_t failed_tries() const { return failed_tries_; }
  // The store's row id of the session in progress (0 outside one, or while its row waits).
  int64_t session_id() const { return pending_.RowId(session_key_); }

  // The kiosk's line about the results at `now_s`: "Results not saved yet: disk full" while
  // records wait, "All results saved" for kSavedNoticeS after; empty otherwise.
  std::string ScreenNotice(double now_s) const;
  // The part of STATUS= about the store: "results not saved: disk full (12 waiting)" while
  // records wait; empty otherwise.
  std::string StatusText() const;

 private:
  // Queues `write` and, unless records already wait (their retry comes on its schedule), or
  // when `now` is set, writes what waits.
  void Record(PendingWrite write, bool now);
  // Writes what waits and keeps the fault's state, the counts and the journal up to date.
  void Flush();
  void Journal(const std::string& line);

  SessionStore* store_;
  PendingWrites pending_;
  int64_t next_key_ = 1;
  int64_t session_key_ = 0;
  int64_t exercise_key_ = 0;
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
};

}  // namespace vt::daemon
