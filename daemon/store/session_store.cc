#include "daemon/store/session_store.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "base/errno_text.h"
#include "daemon/store/row_mapper.h"
#include "daemon/store/schema.h"
#include "daemon/store/statement_use.h"

namespace vt::daemon {
namespace {

// Statements, kept as constants or built once from the row mapper's column lists: the statement
// cache keys on their text without copying it.
constexpr std::string_view kBegin = "BEGIN IMMEDIATE";
constexpr std::string_view kBeginRead = "BEGIN";
constexpr std::string_view kCommit = "COMMIT";
constexpr std::string_view kRollback = "ROLLBACK";
constexpr std::string_view kInsertSession =
    "INSERT INTO sessions (patient_id, program, started, clock, config_path, start_s) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
constexpr std::string_view kEndSession =
    "UPDATE sessions SET ended = ?2, status = ?3, summary = ?4 WHERE id = ?1 AND status IS NULL";
constexpr std::string_view kEndOpenSessions =
    "UPDATE sessions SET ended = ?1, status = 'interrupted', "
    "summary = 'the service stopped during the session' WHERE status IS NULL";
constexpr std::string_view kSelectSessions =
    "SELECT id, patient_id, program, started, clock, config_path, start_s, ended, status, summary "
    "FROM sessions WHERE ?1 = '' OR patient_id = ?1 ORDER BY id";
constexpr std::string_view kSelectSession =
    "SELECT id, patient_id, program, started, clock, config_path, start_s, ended, status, summary "
    "FROM sessions WHERE id = ?1";
constexpr std::string_view kSelectOpenSessionIds =
    "SELECT id FROM sessions WHERE status IS NULL ORDER BY id";

// The column lists as callables (row_mapper.h).
constexpr auto kExerciseList = [](auto& v, auto& r) { rows::ExerciseColumns(v, r); };
constexpr auto kRepetitionList = [](auto& v, auto& r) { rows::RepetitionColumns(v, r); };
constexpr auto kCheckList = [](auto& v, auto& r) { rows::ConstraintCheckColumns(v, r); };
constexpr auto kChangeList = [](auto& v, auto& r) { rows::AdaptationChangeColumns(v, r); };
constexpr auto kEventList = [](auto& v, auto& r) { rows::EventColumns(v, r); };
using CheckRow = rows::ChildRow<ConstraintCheckRecord>;
using ChangeRow = rows::ChildRow<AdaptationChangeRecord>;

const std::string kInsertExercise = rows::InsertSql<ExerciseRecord>("exercises", kExerciseList);
const std::string kInsertRepetition =
    rows::InsertSql<RepetitionRecord>("repetitions", kRepetitionList);
const std::string kInsertCheck = rows::InsertSql<CheckRow>("constraint_checks", kCheckList);
const std::string kInsertChange = rows::InsertSql<ChangeRow>("adaptation_changes", kChangeList);
const std::string kInsertEvent = rows::InsertSql<EventRecord>("events", kEventList);
const std::string kSelectExercises =
    rows::SelectSql<ExerciseRecord>("exercises", kExerciseList, "session_id = ?1", "position, id");
const std::string kSelectExercise =
    rows::SelectSql<ExerciseRecord>("exercises", kExerciseList, "id = ?1", "id");
const std::string kSelectRepetitions = rows::SelectSql<RepetitionRecord>(
    "repetitions", kRepetitionList, "exercise_id = ?1", "position, id");
const std::string kSelectChecks = rows::SelectSql<CheckRow>("constraint_checks", kCheckList,
                                                            "repetition_id = ?1", "position, id");
const std::string kSelectChanges = rows::SelectSql<ChangeRow>("adaptation_changes", kChangeList,
                                                              "repetition_id = ?1", "position, id");
const std::string kSelectEvents =
    rows::SelectSql<EventRecord>("events", kEventList, "session_id = ?1", "time_s, id");
constexpr std::string_view kIntegrityCheck = "PRAGMA integrity_check";

// Sets the umask to 077 for its lifetime, so every file SQLite creates meanwhile (the database,
// its -wal and -shm) is born private rather than made private after a window.
class PrivateUmask {
 public:
  PrivateUmask() : previous_(umask(077)) {}
  ~PrivateUmask() { umask(previous_); }
  PrivateUmask(const PrivateUmask&) = delete;
  PrivateUmask& operator=(const PrivateUmask&) = delete;

 private:
  mode_t previous_;
};

using Binder = rows::BindColumns;

// The current row of kSelectSessions or kSelectSession.
StoredSession ReadSessionRow(sqlite3_stmt* s) {
  rows::ReadColumns row(s, 0);
  StoredSession session;
  session.id = row.Int();
  session.record.patient_id = row.Text();
  session.record.program = row.Text();
  session.record.started = row.Text();
  session.record.clock = ParseClockKind(row.Text()).value_or(ClockKind::kMonotonic);
  session.record.config_path = row.Text();
  session.record.start_s = row.Real();
  SessionEnd end;
  end.ended = row.Text();
  if (!row.IsNull()) {
    end.status = ParseSessionStatus(row.Text()).value_or(SessionStatus::kInterrupted);
    end.summary = row.Text();
    session.end = std::move(end);
  }
  return session;
}

std::string ColumnText(sqlite3_stmt* statement, int column) {
  return rows::ReadColumns(statement, column).Text();
}

// The first column of the first row of `sql`, as text (empty when there is no row).
Result<std::string> QueryText(sqlite3* db, const std::string& path, const char* sql) {
  auto statement = PrepareSql(db, path, sql);
  if (!statement) return statement.error();
  const int rc = sqlite3_step(statement->get());
  if (rc == SQLITE_ROW) return ColumnText(statement->get(), 0);
  if (rc == SQLITE_DONE) return std::string();
  return SqliteError(db, path, std::string("\"") + sql + "\" failed");
}

Result<int64_t> QueryInt(sqlite3* db, const std::string& path, const char* sql) {
  auto statement = PrepareSql(db, path, sql);
  if (!statement) return statement.error();
  const int rc = sqlite3_step(statement->get());
  if (rc == SQLITE_ROW) return rows::ReadColumns(statement->get(), 0).Int();
  if (rc == SQLITE_DONE) return int64_t{0};
  return SqliteError(db, path, std::string("\"") + sql + "\" failed");
}

// Creates the missing directories above `path` with mode 0700 (an existing one is left as it
// is: the service's StateDirectory= already made it).
Status CreateParentDirectories(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return {};
  std::filesystem::path partial;
  for (const auto& part : parent) {
    partial /= part;
    if (mkdir(partial.c_str(), 0700) == 0) continue;
    if (errno != EEXIST) {
      return Error{path, 0, "cannot create the directory " + partial.string() + ": " + ErrnoText()};
    }
  }
  std::error_code error;
  if (!std::filesystem::is_directory(parent, error)) {
    return Error{path, 0, parent.string() + " is not a directory"};
  }
  return {};
}

// Makes the database and its -wal and -shm files (those that exist) mode 0600. SQLite gives a
// -wal or -shm it creates later the database file's mode, so they stay private.
Status MakeFilesPrivate(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    const std::string file = path + suffix;
    if (chmod(file.c_str(), 0600) != 0 && errno != ENOENT) {
      return Error{path, 0, "cannot make " + file + " private (mode 0600): " + ErrnoText()};
    }
  }
  return {};
}

// Checks, inside the migration's transaction, that the database is one this program may
// migrate: ours (or empty) and not newer than this program.
Status CheckMigratable(sqlite3* db, const std::string& path, int64_t version) {
  auto application_id = QueryInt(db, path, "PRAGMA application_id");
  if (!application_id) return application_id.error();
  if (*application_id != 0 && *application_id != kSessionDbApplicationId) {
    return Error{path, 0,
                 "an SQLite database of another program (application_id " +
                     std::to_string(*application_id) + "), not a vtherapist session database"};
  }
  if (version > LatestSchemaVersion()) {
    return Error{path, 0,
                 "the session database has schema version " + std::to_string(version) +
                     ", newer than this program's " + std::to_string(LatestSchemaVersion()) +
                     "; run a newer vtherapist or use another database"};
  }
  if (version == 0) {
    auto objects = QueryInt(db, path, "SELECT count(*) FROM sqlite_schema");
    if (!objects) return objects.error();
    if (*objects != 0) {
      return Error{path, 0,
                   "an SQLite database with tables but no schema version, not a vtherapist "
                   "session database"};
    }
  } else if (*application_id != kSessionDbApplicationId) {
    return Error{path, 0,
                 "an SQLite database with schema version " + std::to_string(version) +
                     " but no vtherapist application_id, not a vtherapist session database"};
  }
  return {};
}

// Applies the missing migrations, each in its own IMMEDIATE transaction that re-reads the
// version under the write lock (so two processes opening a new database do not both migrate).
// Returns the version reached.
Result<int> Migrate(sqlite3* db, const std::string& path) {
  for (;;) {
    if (auto begun = ExecSql(db, path, "BEGIN IMMEDIATE"); !begun) {
      return Error{path, 0, "cannot begin the schema migration: " + begun.error().reason};
    }
    auto fail = [&](const Error& error) -> Result<int> {
      if (sqlite3_get_autocommit(db) == 0) (void)ExecSql(db, path, "ROLLBACK");
      return error;
    };
    auto version = QueryInt(db, path, "PRAGMA user_version");
    if (!version) return fail(version.error());
    if (auto ok = CheckMigratable(db, path, *version); !ok) return fail(ok.error());
    if (*version == LatestSchemaVersion()) {
      if (auto done = ExecSql(db, path, "COMMIT"); !done) return fail(done.error());
      return static_cast<int>(*version);
    }
    const SchemaMigration& step = SchemaMigrations()[static_cast<size_t>(*version)];
    std::string sql = step.sql;
    if (*version == 0) {
      sql += "PRAGMA application_id = " + std::to_string(kSessionDbApplicationId) + ";";
    }
    sql += "PRAGMA user_version = " + std::to_string(step.version) + ";";
    auto applied = ExecSql(db, path, sql);
    if (applied) applied = ExecSql(db, path, "COMMIT");
    if (!applied) {
      return fail(Error{path, 0,
                        "cannot migrate the schema to version " + std::to_string(step.version) +
                            ": " + applied.error().reason});
    }
  }
}

}  // namespace

Result<SessionStore> SessionStore::Open(const std::string& path, const std::string& vfs) {
  if (path.empty()) return Error{"", 0, "the session database path is empty"};
  const PrivateUmask private_umask;
  if (auto created = CreateParentDirectories(path); !created) return created.error();
  auto db = OpenSqlite(path, SqliteOpenMode::kCreate, vfs);
  if (!db) return db.error();
  sqlite3* raw = db->get();
  sqlite3_busy_timeout(raw, kBusyTimeoutMs);

  // Reads only, before anything is written: a file that is not a database, another program's
  // database or a newer schema is refused as it was found (the journal mode is not touched).
  auto found_version = QueryInt(raw, path, "PRAGMA user_version");
  if (!found_version) {
    return Error{path, 0, std::string("cannot read the session database: ") + sqlite3_errmsg(raw)};
  }
  if (auto usable = CheckMigratable(raw, path, *found_version); !usable) return usable.error();

  auto journal = QueryText(raw, path, "PRAGMA journal_mode = WAL");
  if (!journal) return journal.error();
  if (*journal != "wal") {
    return Error{
        path, 0,
        "the session database cannot use a WAL journal (journal_mode is " + *journal + ")"};
  }
  // FULL syncs the WAL at every commit: a committed repetition survives a power cut, not only a
  // crash (NORMAL would). trusted_schema stays on: schemas before version 4 have a
  // CHECK (json_valid(...)) that needs it, and only the service user can write the file. A 256 KiB
  // page cache instead of the default 2000 KiB: the loop writes a row every few seconds and reads
  // little, and an appliance that runs for months should not hold 2 MB for it (RELIABILITY.md,
  // "Soak").
  if (auto set = ExecSql(raw, path,
                         "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; "
                         "PRAGMA cache_size = -256;");
      !set) {
    return set.error();
  }
  if (auto made_private = MakeFilesPrivate(path); !made_private) return made_private.error();
  // Up to date (every open but the first after an upgrade): no write lock needed.
  if (*found_version == LatestSchemaVersion()) {
    return SessionStore(path, std::move(*db), LatestSchemaVersion(), LatestSchemaVersion(),
                        /*read_only=*/false);
  }
  const int file_version = static_cast<int>(*found_version);
  auto version = Migrate(raw, path);
  if (!version) return version.error();
  return SessionStore(path, std::move(*db), *version, file_version, /*read_only=*/false);
}

Result<SessionStore> SessionStore::OpenReadOnly(const std::string& path) {
  if (path.empty()) return Error{"", 0, "the session database path is empty"};
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    return Error{path, 0, "cannot open the session database: " + ErrnoText()};
  }
  if (!S_ISREG(info.st_mode)) return Error{path, 0, "not a regular file"};
  auto opened = OpenSqlite(path, SqliteOpenMode::kReadOnly, "", "cannot open the session database");
  if (!opened) return opened.error();
  SqliteDb db = std::move(*opened);
  sqlite3_busy_timeout(db.get(), kBusyTimeoutMs);
  // The first read parses the header: a file that is not SQLite fails here.
  auto application_id = QueryInt(db.get(), path, "PRAGMA application_id");
  if (!application_id) {
    return Error{path, 0,
                 "not a vtherapist session database (" + application_id.error().reason + ")"};
  }
  if (*application_id != kSessionDbApplicationId) {
    return Error{path, 0,
                 "not a vtherapist session database (SQLite application_id " +
                     std::to_string(*application_id) + ")"};
  }
  auto version = QueryInt(db.get(), path, "PRAGMA user_version");
  if (!version) return version.error();
  if (*version < 1) return Error{path, 0, "a vtherapist session database without a schema"};
  if (*version > LatestSchemaVersion()) {
    return Error{path, 0,
                 "the session database has schema version " + std::to_string(*version) +
                     ", newer than this program's " + std::to_string(LatestSchemaVersion()) +
                     "; run a newer vtherapist"};
  }
  const int file_version = static_cast<int>(*version);
  if (file_version == LatestSchemaVersion()) {
    return SessionStore(path, std::move(db), file_version, file_version, /*read_only=*/true);
  }
  // An older schema: a copy in memory (SQLite's online backup, which reads one consistent
  // snapshot) is migrated, and the file is left as it was.
  auto copied = OpenSqlite(":memory:", SqliteOpenMode::kReadWrite);
  if (!copied) return Error{path, 0, "cannot make a copy in memory: " + copied.error().reason};
  SqliteDb copy = std::move(*copied);
  sqlite3_backup* backup = sqlite3_backup_init(copy.get(), "main", db.get(), "main");
  if (backup == nullptr) return SqliteError(copy.get(), path, "cannot copy the database");
  const int step_rc = sqlite3_backup_step(backup, -1);
  sqlite3_backup_finish(backup);
  if (step_rc != SQLITE_DONE) {
    return Error{path, 0,
                 std::string("cannot copy the database to migrate it: ") + sqlite3_errstr(step_rc)};
  }
  auto migrated = Migrate(copy.get(), path);
  if (!migrated) return migrated.error();
  return SessionStore(path, std::move(copy), *migrated, file_version, /*read_only=*/true);
}

SessionStore::SessionStore(std::string path, SqliteDb db, int schema_version,
                           int file_schema_version, bool read_only)
    : path_(std::move(path)),
      db_(std::move(db)),
      schema_version_(schema_version),
      file_schema_version_(file_schema_version),
      read_only_(read_only) {}

Error SessionStore::DbError(std::string_view what) {
  last_error_code_ = sqlite3_extended_errcode(db_.get());
  return SqliteError(db_.get(), path_, std::string(what));
}

Error SessionStore::ClosedError() const {
  return Error{path_, 0, "the session store was moved from"};
}

Result<sqlite3_stmt*> SessionStore::Statement(std::string_view sql) {
  if (!db_) return ClosedError();
  if (auto found = statements_.find(sql); found != statements_.end()) return found->second.get();
  auto prepared = PrepareSql(db_.get(), path_, std::string(sql));
  if (!prepared) {
    last_error_code_ = sqlite3_extended_errcode(db_.get());
    return prepared.error();
  }
  sqlite3_stmt* statement = prepared->get();
  statements_.emplace(sql, std::move(*prepared));
  return statement;
}

Status SessionStore::StepDone(sqlite3_stmt* statement, std::string_view what) {
  const StatementUse use(statement);
  if (sqlite3_step(statement) != SQLITE_DONE) return DbError("cannot " + std::string(what));
  return {};
}

Result<int64_t> SessionStore::InTransaction(std::string_view what,
                                            const std::function<Result<int64_t>()>& body) {
  last_error_code_ = SQLITE_OK;
  if (read_only_) return Error{path_, 0, "cannot " + std::string(what) + ": opened read-only"};
  auto begin = Statement(kBegin);
  if (!begin) return begin.error();
  if (auto begun = StepDone(*begin, "begin a transaction to " + std::string(what)); !begun) {
    return begun.error();
  }
  auto rollback = [&](const Error& error) -> Result<int64_t> {
    // A failed COMMIT may have rolled back already (SQLITE_FULL, SQLITE_IOERR); then there is
    // no transaction left to end. The write's failure, not the rollback's, is the one kept.
    const int failure_code = last_error_code_;
    if (sqlite3_get_autocommit(db_.get()) == 0) {
      if (auto statement = Statement(kRollback)) (void)StepDone(*statement, "roll back");
    }
    last_error_code_ = failure_code;
    return error;
  };
  Result<int64_t> result = body();
  if (!result) return rollback(result.error());
  auto commit = Statement(kCommit);
  if (!commit) return rollback(commit.error());
  if (auto committed = StepDone(*commit, "commit (" + std::string(what) + ")"); !committed) {
    return rollback(committed.error());
  }
  return result;
}

Result<int64_t> SessionStore::BeginSession(const SessionRecord& session) {
  return InTransaction("begin a session", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertSession);
    if (!statement) return statement.error();
    Binder bind(*statement);
    bind.Text(session.patient_id)
        .Text(session.program)
        .Text(session.started)
        .Text(ClockKindName(session.clock))
        .Text(session.config_path)
        .Real(session.start_s);
    if (!bind.ok()) return DbError("cannot bind the session");
    if (auto done = StepDone(*statement, "add the session"); !done) return done.error();
    return static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
  });
}

Result<int64_t> SessionStore::BeginExercise(const ExerciseRecord& exercise) {
  return InTransaction("begin an exercise", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertExercise);
    if (!statement) return statement.error();
    Binder bind(*statement);
    kExerciseList(bind, exercise);
    if (!bind.ok()) return DbError("cannot bind the exercise");
    if (auto done = StepDone(*statement, "add exercise " + std::to_string(exercise.index) +
                                             " to session " + std::to_string(exercise.session_id));
        !done) {
      return done.error();
    }
    const auto id = static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
    if (outbox_encoder_) {
      auto session = ReadSession(exercise.session_id);
      if (!session) return session.error();
      const Stored<ExerciseRecord> stored{id, exercise};
      if (auto queued = Enqueue([&](const OutboxEncoder& encoder) {
            return encoder.ExerciseBegun(*session, stored);
          });
          !queued) {
        return queued.error();
      }
    }
    return id;
  });
}

Result<int64_t> SessionStore::AddRepetition(const RepetitionRecord& repetition) {
  return InTransaction("add a repetition", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertRepetition);
    if (!statement) return statement.error();
    Binder bind(*statement);
    kRepetitionList(bind, repetition);
    if (!bind.ok()) return DbError("cannot bind the repetition");
    if (auto done =
            StepDone(*statement, "add repetition " + std::to_string(repetition.index) +
                                     " to exercise " + std::to_string(repetition.exercise_id));
        !done) {
      return done.error();
    }
    const auto id = static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
    if (auto children = AddRepetitionChildren(id, repetition); !children) {
      return children.error();
    }
    if (outbox_encoder_) {
      auto exercise = ReadExercise(repetition.exercise_id);
      if (!exercise) return exercise.error();
      auto session = ReadSession(exercise->record.session_id);
      if (!session) return session.error();
      const Stored<RepetitionRecord> stored{id, repetition};
      if (auto queued = Enqueue([&](const OutboxEncoder& encoder) {
            return encoder.RepetitionAdded(*session, *exercise, stored);
          });
          !queued) {
        return queued.error();
      }
    }
    return id;
  });
}

Status SessionStore::AddRepetitionChildren(int64_t repetition_id,
                                           const RepetitionRecord& repetition) {
  // One statement per child kind, bound once per row (a repetition has a handful of each).
  auto insert = [&](std::string_view sql, const auto& records, auto list,
                    std::string_view what) -> Status {
    for (size_t i = 0; i < records.size(); ++i) {
      auto statement = Statement(sql);
      if (!statement) return statement.error();
      const rows::ChildRow<std::decay_t<decltype(records[i])>> row{repetition_id,
                                                                   static_cast<int>(i), records[i]};
      Binder bind(*statement);
      list(bind, row);
      if (!bind.ok()) return DbError("cannot bind the " + std::string(what));
      if (auto done = StepDone(*statement, "add a " + std::string(what) + " to repetition " +
                                               std::to_string(repetition_id));
          !done) {
        return done.error();
      }
    }
    return {};
  };
  if (auto checks = insert(kInsertCheck, repetition.metrics.checks, kCheckList, "constraint check");
      !checks) {
    return checks;
  }
  return insert(kInsertChange, repetition.adaptation, kChangeList, "adaptation change");
}

Result<int64_t> SessionStore::AddEvent(const EventRecord& event) {
  return InTransaction("add an event", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertEvent);
    if (!statement) return statement.error();
    Binder bind(*statement);
    kEventList(bind, event);
    if (!bind.ok()) return DbError("cannot bind the event");
    if (auto done = StepDone(*statement, "add a \"" + event.kind + "\" event to session " +
                                             std::to_string(event.session_id));
        !done) {
      return done.error();
    }
    return static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
  });
}

Status SessionStore::EndSession(int64_t session_id, const SessionEnd& end) {
  auto ended = InTransaction("end a session", [&]() -> Result<int64_t> {
    auto statement = Statement(kEndSession);
    if (!statement) return statement.error();
    Binder bind(*statement);
    bind.Int(session_id).Text(end.ended).Text(SessionStatusName(end.status)).Text(end.summary);
    if (!bind.ok()) return DbError("cannot bind the session's end");
    if (auto done = StepDone(*statement, "end session " + std::to_string(session_id)); !done) {
      return done.error();
    }
    if (sqlite3_changes(db_.get()) == 0) {
      return Error{path_, 0,
                   "cannot end session " + std::to_string(session_id) +
                       ": no such session, or it has already ended"};
    }
    if (auto queued = EnqueueSessionEnd(session_id); !queued) return queued.error();
    return session_id;
  });
  if (!ended) return ended.error();
  return {};
}

Result<int> SessionStore::EndOpenSessionsAsInterrupted(const std::string& found_at) {
  auto count = InTransaction("end open sessions", [&]() -> Result<int64_t> {
    // Their ids first, for the outbox, in the same transaction as the update.
    std::vector<int64_t> open;
    if (outbox_encoder_) {
      auto select = Statement(kSelectOpenSessionIds);
      if (!select) return select.error();
      const StatementUse use(*select);
      int rc;
      while ((rc = sqlite3_step(*select)) == SQLITE_ROW) {
        open.push_back(sqlite3_column_int64(*select, 0));
      }
      if (rc != SQLITE_DONE) return DbError("cannot read the open sessions");
    }
    auto statement = Statement(kEndOpenSessions);
    if (!statement) return statement.error();
    Binder bind(*statement);
    bind.Text(found_at);
    if (!bind.ok()) return DbError("cannot bind the time");
    if (auto done = StepDone(*statement, "end the open sessions"); !done) return done.error();
    const auto changed = static_cast<int64_t>(sqlite3_changes(db_.get()));
    for (int64_t id : open) {
      if (auto queued = EnqueueSessionEnd(id); !queued) return queued.error();
    }
    return changed;
  });
  if (!count) return count.error();
  return static_cast<int>(*count);
}

Result<std::vector<StoredSession>> SessionStore::Sessions(const std::string& patient) {
  auto statement = Statement(kSelectSessions);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!Binder(s).Text(patient).ok()) return DbError("cannot bind the patient");
  std::vector<StoredSession> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) out.push_back(ReadSessionRow(s));
  if (rc != SQLITE_DONE) return DbError("cannot read the sessions");
  return out;
}

Result<StoredSession> SessionStore::ReadSession(int64_t id) {
  auto statement = Statement(kSelectSession);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!Binder(s).Int(id).ok()) return DbError("cannot bind the session's id");
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) return ReadSessionRow(s);
  if (rc == SQLITE_DONE) return Error{path_, 0, "no session " + std::to_string(id)};
  return DbError("cannot read session " + std::to_string(id));
}

Status SessionStore::EnqueueSessionEnd(int64_t session_id) {
  if (!outbox_encoder_) return {};
  auto session = ReadSession(session_id);
  if (!session) return session.error();
  auto events = Events(session_id);
  if (!events) return events.error();
  return Enqueue(
      [&](const OutboxEncoder& encoder) { return encoder.SessionEnded(*session, *events); });
}

// Reads every row of `statement` (bound to its parent's id) into Stored<Record>s through `list`.
template <typename Record, typename List>
Result<std::vector<Stored<Record>>> ReadRows(sqlite3_stmt* s, int64_t parent_id, List list,
                                             const std::function<Error()>& db_error) {
  const StatementUse use(s);
  if (!Binder(s).Int(parent_id).ok()) return db_error();
  std::vector<Stored<Record>> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    rows::ReadColumns row(s, 0);
    Stored<Record> stored;
    stored.id = row.Int();
    list(row, stored.record);
    out.push_back(std::move(stored));
  }
  if (rc != SQLITE_DONE) return db_error();
  return out;
}

Result<std::vector<Stored<ExerciseRecord>>> SessionStore::Exercises(int64_t session_id) {
  auto statement = Statement(kSelectExercises);
  if (!statement) return statement.error();
  return ReadRows<ExerciseRecord>(*statement, session_id, kExerciseList, [&] {
    return DbError("cannot read the exercises of session " + std::to_string(session_id));
  });
}

Result<Stored<ExerciseRecord>> SessionStore::ReadExercise(int64_t id) {
  auto statement = Statement(kSelectExercise);
  if (!statement) return statement.error();
  auto exercises = ReadRows<ExerciseRecord>(*statement, id, kExerciseList, [&] {
    return DbError("cannot read exercise " + std::to_string(id));
  });
  if (!exercises) return exercises.error();
  if (exercises->empty()) return Error{path_, 0, "no exercise " + std::to_string(id)};
  return std::move(exercises->front());
}

Result<std::vector<Stored<RepetitionRecord>>> SessionStore::Repetitions(int64_t exercise_id) {
  auto statement = Statement(kSelectRepetitions);
  if (!statement) return statement.error();
  auto repetitions = ReadRows<RepetitionRecord>(*statement, exercise_id, kRepetitionList, [&] {
    return DbError("cannot read the repetitions of exercise " + std::to_string(exercise_id));
  });
  if (!repetitions) return repetitions.error();
  for (Stored<RepetitionRecord>& repetition : *repetitions) {
    if (auto children = ReadRepetitionChildren(&repetition); !children) return children.error();
  }
  return repetitions;
}

Status SessionStore::ReadRepetitionChildren(Stored<RepetitionRecord>* repetition) {
  const std::string of = " of repetition " + std::to_string(repetition->id);
  auto checks_statement = Statement(kSelectChecks);
  if (!checks_statement) return checks_statement.error();
  auto checks = ReadRows<CheckRow>(*checks_statement, repetition->id, kCheckList,
                                   [&] { return DbError("cannot read the checks" + of); });
  if (!checks) return checks.error();
  repetition->record.metrics.checks.clear();
  for (auto& check : *checks) {
    repetition->record.metrics.checks.push_back(std::move(check.record.record));
  }
  auto changes_statement = Statement(kSelectChanges);
  if (!changes_statement) return changes_statement.error();
  auto changes = ReadRows<ChangeRow>(*changes_statement, repetition->id, kChangeList,
                                     [&] { return DbError("cannot read the changes" + of); });
  if (!changes) return changes.error();
  repetition->record.adaptation.clear();
  for (auto& change : *changes) {
    repetition->record.adaptation.push_back(std::move(change.record.record));
  }
  return {};
}

Result<std::vector<Stored<EventRecord>>> SessionStore::Events(int64_t session_id) {
  auto statement = Statement(kSelectEvents);
  if (!statement) return statement.error();
  return ReadRows<EventRecord>(*statement, session_id, kEventList, [&] {
    return DbError("cannot read the events of session " + std::to_string(session_id));
  });
}

Status SessionStore::ReadConsistently(const std::function<Status()>& reads) {
  auto begin = Statement(kBeginRead);
  if (!begin) return begin.error();
  if (auto begun = StepDone(*begin, "begin a read transaction"); !begun) return begun;
  Status result = reads();
  // COMMIT of a read transaction only releases its snapshot.
  if (auto commit = Statement(kCommit)) (void)StepDone(*commit, "end the read transaction");
  return result;
}

Result<std::string> SessionStore::IntegrityCheck() {
  auto statement = Statement(kIntegrityCheck);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  std::string out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (!out.empty()) out += '\n';
    out += ColumnText(s, 0);
  }
  if (rc != SQLITE_DONE) return DbError("cannot check the database's integrity");
  return out;
}

}  // namespace vt::daemon
