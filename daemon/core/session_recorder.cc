#include "daemon/core/session_recorder.h"

#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "base/loop_core.h"
#include "daemon/core/metrics_json.h"

namespace vt::daemon {

RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = outcome.index;
  r.start_s = outcome.start_s;
  r.end_s = outcome.end_s;
  r.parameters = {outcome.parameters.amplitude, outcome.parameters.hold_s,
                  outcome.parameters.wait_s, outcome.parameters.speed};
  const motion::RepetitionMetrics& m = outcome.metrics;
  r.metrics.tracked = m.valid;
  r.metrics.trajectory_m = m.trajectory_m;
  r.metrics.apex_m = m.apex_m;
  r.metrics.hold_m = m.hold_m;
  r.metrics.hold_completion = m.hold_completion;
  r.metrics.rom_elevation_deg = m.rom.elevation_deg;
  r.metrics.rom_plane_deg = m.rom.plane_deg;
  r.metrics.rom_plane = std::string(motion::ElevationPlaneName(m.rom.plane_deg));
  r.metrics.target_rom_deg = m.target_rom.elevation_deg;
  r.metrics.score = m.score;
  r.metrics.score_text = m.score_text;
  for (const motion::ConstraintResult& c : m.constraints) {
    r.metrics.checks.push_back({c.joint, std::string(motion::ConstraintTypeName(c.type)),
                                c.reference, c.max_deviation_m, c.violated_s, c.violated,
                                c.reminder});
  }
  for (const motion::ParameterChange& c : outcome.adaptation.changes) {
    r.adaptation.push_back({std::string(c.parameter), c.from, c.to, c.reason});
  }
  return r;
}

StoreRecorder::StoreRecorder(SessionStore* store, StoreWriting writing, size_t capacity)
    : store_(store), pending_(capacity) {
  if (writing == StoreWriting::kBackground)
    writer_ = std::thread([this] {
      StayOffTheLoopCore();
      WriteInBackground();
    });
}

StoreRecorder::~StoreRecorder() { StopWriter(); }

void StoreRecorder::Journal(const std::string& line) {
  std::fprintf(stderr, "vtherapistd: session store: %s\n", line.c_str());
}

void StoreRecorder::Record(PendingWrite write, bool now, bool ends_session) {
  bool flush = now;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (WaitingLocked() < pending_.capacity()) {
      inbox_.push_back(std::move(write));
    } else {
      DropPastCapacity();
    }
    // With the end in the inbox, in one step: a Flush that sees the session over and its pending
    // writes done forgets the session's keys, and one that ran between the two would have
    // forgotten them before the end was written (the end then had no session row to go to).
    if (ends_session) session_over_ = true;
    // While records wait for a retry, new ones join them and go on the retry's schedule.
    flush = flush || fault_ == StoreFault::kNone;
  }
  if (flush) RequestFlush();
}

size_t StoreRecorder::WaitingLocked() const { return queued_ + inbox_.size(); }

void StoreRecorder::DropPastCapacity() {
  ++lost_;
  ++dropped_past_capacity_;
  if (dropped_past_capacity_ == 1 || now_s_ - last_journal_s_ >= kJournalIntervalS) {
    Journal(std::to_string(pending_.capacity()) +
            " records already wait to be saved: newer ones are dropped (" +
            std::to_string(dropped_past_capacity_) + " so far)");
    last_journal_s_ = now_s_;
  }
}

void StoreRecorder::RequestFlush() {
  if (!writer_.joinable()) {
    Flush();
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    flush_requested_ = true;
  }
  wake_.notify_one();
}

void StoreRecorder::WriteInBackground() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return flush_requested_ || stopping_; });
    const bool last = stopping_;
    flush_requested_ = false;
    lock.unlock();
    Flush();
    lock.lock();
    if (last) return;
  }
}

void StoreRecorder::StopWriter() {
  if (!writer_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  writer_.join();
}

void StoreRecorder::Flush() {
  StoreFault before = StoreFault::kNone;
  bool forget_keys = false;
  bool watch_outbox = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (PendingWrite& write : inbox_) {
      if (!pending_.Push(std::move(write))) DropPastCapacity();
    }
    inbox_.clear();
    queued_ = pending_.size();
    before = fault_;
    forget_keys = session_over_;
    watch_outbox = watch_outbox_;
    last_try_s_ = now_s_;
  }
  // The slow part, outside the lock: each write is a transaction synced to disk.
  const FlushResult result = pending_.Flush(store_);
  if (forget_keys && pending_.empty()) pending_.ForgetKeys();
  std::optional<OutboxCounts> outbox;
  if (watch_outbox) {
    // Read where the store is owned (this thread); a failed read keeps the last counts.
    if (auto counts = store_->Outbox()) outbox = std::move(*counts);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  if (outbox) outbox_ = std::move(*outbox);
  session_row_id_ = pending_.RowId(session_key_);
  UpdateAfterFlush(result, before, pending_.size());
}

void StoreRecorder::UpdateAfterFlush(const FlushResult& result, StoreFault before,
                                     size_t still_waiting) {
  queued_ = still_waiting;
  if (before != StoreFault::kNone) {
    written_late_ += result.written;
    late_this_fault_ += result.written;
  }
  lost_ += result.dropped;
  for (const Error& error : result.refused) Journal(error.Message() + " (not kept)");
  if (result.fault != StoreFault::kNone) {
    ++failed_tries_;
    fault_ = result.fault;
    const std::string what = std::string(StoreFaultText(fault_));
    if (before == StoreFault::kNone) {
      fault_since_s_ = now_s_;
      late_this_fault_ = 0;
      Journal("results not saved (" + what + "): " + result.error->Message() + "; " +
              std::to_string(still_waiting) + " record(s) kept in memory, retried every " +
              std::to_string(static_cast<int>(kRetryIntervalS)) + " s");
      last_journal_s_ = now_s_;
    } else if (fault_ != before || now_s_ - last_journal_s_ >= kJournalIntervalS) {
      Journal("results still not saved (" + what + "): " + result.error->Message() + "; " +
              std::to_string(still_waiting) + " record(s) waiting");
      last_journal_s_ = now_s_;
    }
    return;
  }
  if (before != StoreFault::kNone) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "results saved again: %lld record(s) written late, after %.0f s of %s",
                  static_cast<long long>(late_this_fault_), now_s_ - fault_since_s_,
                  std::string(StoreFaultText(before)).c_str());
    Journal(line);
    last_journal_s_ = now_s_;
    saved_at_s_ = now_s_;
    fault_ = StoreFault::kNone;
  }
}

void StoreRecorder::Retry(double now_s) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    now_s_ = now_s;
    const bool outbox_due = watch_outbox_ && now_s - last_outbox_read_s_ >= kOutboxReadIntervalS;
    if (outbox_due) last_outbox_read_s_ = now_s;
    const bool retry_due = WaitingLocked() > 0 && now_s - last_try_s_ >= kRetryIntervalS;
    if (!retry_due && !outbox_due) return;
    // Due: counted from now, so a slow write is not asked for again while it runs.
    if (retry_due) last_try_s_ = now_s;
  }
  RequestFlush();
}

size_t StoreRecorder::FlushAtShutdown() {
  StopWriter();  // its last Flush writes what it can
  if (pending() == 0) return 0;
  Flush();
  const size_t waiting = pending();
  if (waiting > 0) {
    const std::lock_guard<std::mutex> lock(mutex_);
    Journal(std::to_string(waiting) + " record(s) could not be saved (" +
            std::string(StoreFaultText(fault_)) + ") and are lost as the service stops");
  }
  return waiting;
}

void StoreRecorder::WatchOutbox() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    watch_outbox_ = true;
  }
  RequestFlush();  // the first read
}

OutboxCounts StoreRecorder::outbox() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return outbox_;
}

StoreFault StoreRecorder::fault() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return fault_;
}

size_t StoreRecorder::pending() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return WaitingLocked();
}

int64_t StoreRecorder::written_late() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return written_late_;
}

int64_t StoreRecorder::lost() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

int64_t StoreRecorder::failed_tries() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return failed_tries_;
}

int64_t StoreRecorder::session_id() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return session_row_id_;
}

config::MessageText StoreRecorder::ScreenNotice(double now_s) const {
  using config::MessageId;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fault_ != StoreFault::kNone) {
    return {MessageId::kStoreNotSaved, {{"reason", *StoreFaultMessage(fault_)}}};
  }
  if (now_s - saved_at_s_ < kSavedNoticeS) return {MessageId::kStoreAllSaved};
  if (outbox_.refused > 0) return {MessageId::kOutboxFull};
  if (outbox_.pending >= kOutboxScreenRows) {
    return {MessageId::kOutboxWaiting, {{"count", std::to_string(outbox_.pending)}}};
  }
  return {};
}

std::string StoreRecorder::StatusText() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::string text;
  if (fault_ != StoreFault::kNone) {
    text = "results not saved: " + std::string(StoreFaultText(fault_)) + " (" +
           std::to_string(WaitingLocked()) + " waiting)";
  }
  if (watch_outbox_ && (outbox_.pending > 0 || outbox_.refused > 0)) {
    if (!text.empty()) text += "; ";
    text += "outbox: " + std::to_string(outbox_.pending) + " to send";
    if (!outbox_.oldest_created.empty()) text += " (since " + outbox_.oldest_created + ")";
    if (outbox_.refused > 0) text += ", " + std::to_string(outbox_.refused) + " refused (full)";
  }
  return text;
}

void StoreRecorder::SessionStarted(const SessionRecord& session) {
  int64_t key = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    key = session_key_ = next_key_++;
    session_over_ = false;
  }
  exercise_key_ = 0;
  Record({session, key, 0}, false);
}

void StoreRecorder::ExerciseStarted(int index, const config::ProgramExercise& exercise,
                                    double target_rom_deg) {
  const int64_t session_key = CurrentSessionKey();
  if (session_key == 0) return;
  ExerciseRecord record;
  record.index = index;
  record.name = exercise.entry.name;
  record.demonstration = exercise.entry.demonstration;
  record.prescription = exercise.prescription;
  record.sets = exercise.sets;
  record.target_rom_deg = target_rom_deg;
  exercise_key_ = next_key_++;
  Record({std::move(record), exercise_key_, session_key}, false);
}

void StoreRecorder::RepetitionDone(const RepetitionOutcome& outcome) {
  if (exercise_key_ == 0) return;
  Record({ToRecord(outcome, 0), 0, exercise_key_}, false);
}

void StoreRecorder::Event(double time_s, std::string_view kind, std::string_view detail) {
  int64_t session_key = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    session_key = session_key_;
    now_s_ = time_s;
  }
  if (session_key == 0) return;  // events outside a session go to the log only
  Record({EventRecord{0, time_s, std::string(kind), std::string(detail)}, 0, session_key}, false);
}

void StoreRecorder::SessionEnded(const SessionEnd& end) {
  int64_t session_key = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    session_key = session_key_;
    session_key_ = 0;
  }
  if (session_key == 0) return;
  exercise_key_ = 0;
  // The end is tried at once, with everything still waiting before it.
  Record({end, 0, session_key}, true, /*ends_session=*/true);
}

int64_t StoreRecorder::CurrentSessionKey() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return session_key_;
}

}  // namespace vt::daemon
