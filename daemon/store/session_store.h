// The session store: every session, exercise, repetition (parameters, metrics, target range of
// motion, constraint checks, adaptation changes) and event in an SQLite database (DESIGN.md:
// results are kept for the clinician; the unit survives power cuts and never stores camera
// images). The service writes through it and the report reads through it: one schema
// (schema.h), one row mapper (row_mapper.h), one writer, one read-only open.
//
// Durability: WAL journal with synchronous=FULL, and each write is its own transaction (a
// repetition with its checks and changes is one), so once a write returns its id the rows survive
// SIGKILL and power loss, and PRAGMA integrity_check stays "ok". Privacy: the database and its
// -wal/-shm files are mode 0600, a directory the store creates is 0700.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "base/result.h"
#include "daemon/store/outbox.h"
#include "daemon/store/records.h"
#include "daemon/store/sqlite_handle.h"

namespace vt::daemon {

// An open session database. Move-only; a moved-from store refuses every call with an error. Not
// thread-safe: one thread (the service's loop) owns it.
class SessionStore {
 public:
  // Milliseconds a write waits for another connection (the report tool) to release its lock.
  static constexpr int kBusyTimeoutMs = 5000;

  // Opens or creates the database at `path`: creates missing parent directories with mode 0700,
  // the files with mode 0600 (and makes an existing database 0600), switches to WAL with
  // synchronous=FULL and foreign keys on, and applies the missing schema migrations. Errors name
  // `path` and say why: SQLite's message, "not a database", another program's database, or a
  // schema newer than this program's. The umask is 077 while it runs (process-wide). `vfs` names
  // the SQLite VFS the connection uses (empty: the default; the fault tests register one that
  // fails writes on demand).
  static Result<SessionStore> Open(const std::string& path, const std::string& vfs = "");

  // Opens an existing database at `path` for reading only: never creates, migrates or writes the
  // file, so a report can run beside the service and cannot change the clinician's records.
  // A database of an older schema is copied into memory and migrated there, so it reads like a
  // new one. Every write on the store is refused. Errors name `path`: a missing file, a file that
  // is not SQLite, another program's database, one without a schema, a schema newer than this
  // program's.
  static Result<SessionStore> OpenReadOnly(const std::string& path);

  SessionStore(SessionStore&&) noexcept = default;
  SessionStore& operator=(SessionStore&&) noexcept = default;
  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;
  ~SessionStore() = default;

  // Writes. Each is one transaction, committed (synced to disk) when it returns; the id is the
  // new row's, > 0. A record that refers to a missing parent (session, exercise) is refused.
  Result<int64_t> BeginSession(const SessionRecord& session);
  Result<int64_t> BeginExercise(const ExerciseRecord& exercise);
  Result<int64_t> AddRepetition(const RepetitionRecord& repetition);
  Result<int64_t> AddEvent(const EventRecord& event);
  // Records how session `session_id` ended; refused when it is missing or already ended.
  Status EndSession(int64_t session_id, const SessionEnd& end);
  // Ends every session that never ended (the service died during it) as kInterrupted at
  // `found_at` (ISO-8601 wall clock); returns how many. Meant for start-up.
  Result<int> EndOpenSessionsAsInterrupted(const std::string& found_at);

  // Reads. Sessions in the order they were written, of `patient` (every patient when empty);
  // exercises and repetitions by position (then id), each repetition with its checks and changes;
  // events by time (then id).
  Result<std::vector<StoredSession>> Sessions(const std::string& patient = "");
  Result<std::vector<Stored<ExerciseRecord>>> Exercises(int64_t session_id);
  Result<std::vector<Stored<RepetitionRecord>>> Repetitions(int64_t exercise_id);
  Result<std::vector<Stored<EventRecord>>> Events(int64_t session_id);
  // Runs `reads` in one read transaction, so what they read is one moment of the database (a
  // session the service is writing meanwhile is seen whole or as it was).
  Status ReadConsistently(const std::function<Status()>& reads);

  // The outbox (outbox.h). Rows kept at most by default: weeks offline of a unit that records a
  // few hundred repetitions a day, at a few KiB each.
  static constexpr int64_t kDefaultOutboxCapacity = 50000;
  // From now on, BeginExercise, AddRepetition, EndSession and EndOpenSessionsAsInterrupted also
  // write what `encoder` makes of their records into the outbox, in their transaction; null
  // stops it (the default: a unit without an uplink keeps no outbox). `capacity` >= 1 rows: an
  // entry that would go past it is refused and counted (OutboxCounts::refused), so the oldest
  // rows are kept and the record itself is still stored.
  void SetOutboxEncoder(std::shared_ptr<const OutboxEncoder> encoder,
                        int64_t capacity = kDefaultOutboxCapacity);
  // Appends `entries` to the outbox in one transaction, under the same capacity (the tests', and
  // a tool's, way in; the service's rows come through the encoder). Returns how many were taken.
  Result<int64_t> AddToOutbox(std::span<const OutboxEntry> entries);
  // Up to `limit` (>= 1) rows with a sequence number above `after_seq`, oldest first.
  Result<std::vector<OutboxRow>> OutboxAfter(int64_t after_seq, int limit);
  // Deletes the rows `seqs` (acknowledged by the broker), in one transaction; a sequence number
  // not in the outbox is ignored. Returns how many were deleted.
  Result<int64_t> DeleteFromOutbox(std::span<const int64_t> seqs);
  Result<OutboxCounts> Outbox();

  // PRAGMA integrity_check's answer, its lines joined with '\n': "ok" for a sound database.
  Result<std::string> IntegrityCheck();

  // SQLite's extended result code for the last call that failed with an SQLite error
  // (SQLITE_FULL, SQLITE_IOERR_WRITE, ...); 0 (SQLITE_OK) when the last write failed for another
  // reason (a missing parent, an ended session) or nothing has failed. Each write resets it.
  int last_error_code() const { return last_error_code_; }

  // The database file, as passed to Open.
  const std::string& path() const { return path_; }
  // The schema version in use (LatestSchemaVersion() once open).
  int schema_version() const { return schema_version_; }
  // The version the file had when opened (older than schema_version() for an old database opened
  // read-only, which was migrated in memory).
  int file_schema_version() const { return file_schema_version_; }
  bool read_only() const { return read_only_; }

 private:
  SessionStore(std::string path, SqliteDb db, int schema_version, int file_schema_version,
               bool read_only);

  // The cached prepared statement for `sql`, which must have static storage (the cache keys on
  // the text without copying it).
  Result<sqlite3_stmt*> Statement(std::string_view sql);
  // Runs `body` between BEGIN IMMEDIATE and COMMIT; rolls back when either fails. `what` names
  // the write for the error message.
  Result<int64_t> InTransaction(std::string_view what,
                                const std::function<Result<int64_t>()>& body);
  // Inserts `repetition`'s checks and changes under its new id, inside its transaction.
  Status AddRepetitionChildren(int64_t repetition_id, const RepetitionRecord& repetition);
  // The session and the exercise with row id `id`, inside a write's transaction (for the
  // encoder); an error when missing.
  Result<StoredSession> ReadSession(int64_t id);
  Result<Stored<ExerciseRecord>> ReadExercise(int64_t id);
  // Enqueues what the encoder makes of session `session_id` as it now stands (ended).
  Status EnqueueSessionEnd(int64_t session_id);
  // Writes what the encoder makes of a record (`encode` calls it) into the outbox, inside the
  // record's transaction; nothing without an encoder. An exception from the encoder, or an
  // outbox that is full, counts the entries as refused; only a database error fails the write.
  Status Enqueue(const std::function<std::vector<OutboxEntry>(const OutboxEncoder&)>& encode);
  // Inserts `entries` up to the capacity and counts the others as refused; returns how many
  // were inserted. Inside a transaction.
  Result<int64_t> InsertOutboxEntries(std::span<const OutboxEntry> entries);
  // Reads the checks and changes of a repetition read back.
  Status ReadRepetitionChildren(Stored<RepetitionRecord>* repetition);
  // Steps `statement` (an INSERT or UPDATE, already bound) to completion.
  Status StepDone(sqlite3_stmt* statement, std::string_view what);
  // An error for this database: "`what`: <SQLite's message>"; keeps SQLite's code for
  // last_error_code().
  Error DbError(std::string_view what);
  // The error every call returns on a moved-from store.
  Error ClosedError() const;

  std::string path_;
  SqliteDb db_;  // declared before statements_, so the statements are finalized first
  std::unordered_map<std::string_view, SqliteStatement> statements_;
  int schema_version_ = 0;
  int file_schema_version_ = 0;
  bool read_only_ = false;
  int last_error_code_ = 0;
  std::shared_ptr<const OutboxEncoder> outbox_encoder_;
  int64_t outbox_capacity_ = kDefaultOutboxCapacity;
};

}  // namespace vt::daemon
