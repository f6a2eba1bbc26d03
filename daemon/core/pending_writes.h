// The session's writes the store has not taken yet, kept in memory in the order they were made
// and written in that order once the store works again (RELIABILITY.md, "Faults"). A session or
// an exercise gets a key when it is recorded, before the store gives it a row id; the writes that
// refer to it (an exercise, event or end to its session, a repetition to its exercise) carry that
// key, and the queue puts the row id in when it writes them, so a repetition whose exercise was
// itself waiting lands under the right row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <variant>
#include <vector>

#include "base/result.h"
#include "daemon/core/store_fault.h"
#include "daemon/store/records.h"
#include "daemon/store/session_store.h"

namespace vt::daemon {

// One write: what it stores, the key of the row it creates and the key of the row it refers to.
// The record's own session_id or exercise_id is ignored: the parent's row id replaces it.
struct PendingWrite {
  std::variant<SessionRecord, ExerciseRecord, RepetitionRecord, EventRecord, SessionEnd> record;
  // The key of the session (SessionRecord) or exercise (ExerciseRecord) this write creates, > 0;
  // 0 for the others.
  int64_t key = 0;
  // The key of the row it refers to: its session (ExerciseRecord, EventRecord, SessionEnd) or its
  // exercise (RepetitionRecord), > 0; 0 for a SessionRecord.
  int64_t parent_key = 0;
};

// What one Flush did.
struct FlushResult {
  int written = 0;  // writes the store took
  // Writes dropped: refused by the store for good (their errors in `refused`), or referring to a
  // row that was itself dropped.
  int dropped = 0;
  std::vector<Error> refused;
  // Why writing stopped with writes still waiting (kNone when none waits), and the store's error.
  StoreFault fault = StoreFault::kNone;
  std::optional<Error> error;
};

// A bounded FIFO of writes. Not thread-safe: the service's loop owns it.
class PendingWrites {
 public:
  // Writes kept at most by default: hours of a session (a repetition every few seconds, a few
  // events around each), so only a store that stays broken for that long loses records.
  static constexpr size_t kDefaultCapacity = 4096;

  // `capacity` >= 1 writes.
  explicit PendingWrites(size_t capacity = kDefaultCapacity) : capacity_(capacity) {}

  // Appends `write` after those waiting; false, and nothing kept, when `capacity` writes already
  // wait (the caller counts it as lost).
  bool Push(PendingWrite write);

  // Writes the waiting writes to `store` in order, each in its own transaction, until none is
  // left or one fails with a retried fault (IsRetried): that one stays first and every later one
  // waits behind it. A write the store refuses for good, or whose parent was dropped, is dropped
  // and the next goes on. A write the store took is never written again.
  FlushResult Flush(SessionStore* store);

  size_t size() const { return writes_.size(); }
  bool empty() const { return writes_.empty(); }
  size_t capacity() const { return capacity_; }
  // The store's row id for `key`: 0 while its write waits, or when it was dropped.
  int64_t RowId(int64_t key) const;
  // Forgets the row ids of written keys; only while nothing waits (between sessions), or later
  // writes referring to them are dropped.
  void ForgetKeys() { row_ids_.clear(); }

 private:
  // Writes `write` with its parent resolved to `parent_id`; the new row's id (or the session's
  // for an end).
  Result<int64_t> WriteOne(SessionStore* store, const PendingWrite& write, int64_t parent_id);

  std::deque<PendingWrite> writes_;
  std::unordered_map<int64_t, int64_t> row_ids_;  // key -> row id, of written sessions, exercises
  size_t capacity_;
};

}  // namespace vt::daemon
