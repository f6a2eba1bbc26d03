#include "daemon/core/session_store.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

#include "daemon/core/store_schema.h"

namespace vt::daemon {
namespace {

// Statements, kept as constants: the statement cache keys on their text without copying it.
constexpr std::string_view kBegin = "BEGIN IMMEDIATE";
constexpr std::string_view kCommit = "COMMIT";
constexpr std::string_view kRollback = "ROLLBACK";
constexpr std::string_view kInsertSession =
    "INSERT INTO sessions (patient_id, program, started, clock, config_path) "
    "VALUES (?1, ?2, ?3, ?4, ?5)";
constexpr std::string_view kInsertExercise =
    "INSERT INTO exercises (session_id, position, name, demonstration, amplitude, hold_s, wait_s, "
    "speed, repetitions, sets) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)";
constexpr std::string_view kInsertRepetition =
    "INSERT INTO repetitions (exercise_id, position, start_s, end_s, amplitude, hold_s, wait_s, "
    "speed, trajectory_m, apex_m, hold_m, hold_completion, rom_elevation_deg, rom_plane_deg, "
    "rom_plane, score, score_text, violations, adaptation_log) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)";
constexpr std::string_view kInsertEvent =
    "INSERT INTO events (session_id, time_s, kind, detail) VALUES (?1, ?2, ?3, ?4)";
constexpr std::string_view kEndSession =
    "UPDATE sessions SET ended = ?2, status = ?3, summary = ?4 WHERE id = ?1 AND status IS NULL";
constexpr std::string_view kEndOpenSessions =
    "UPDATE sessions SET ended = ?1, status = 'interrupted', "
    "summary = 'the service stopped during the session' WHERE status IS NULL";
constexpr std::string_view kSelectSessions =
    "SELECT id, patient_id, program, started, clock, config_path, ended, status, summary "
    "FROM sessions ORDER BY id";
constexpr std::string_view kSelectExercises =
    "SELECT id, session_id, position, name, demonstration, amplitude, hold_s, wait_s, speed, "
    "repetitions, sets FROM exercises WHERE session_id = ?1 ORDER BY id";
constexpr std::string_view kSelectRepetitions =
    "SELECT id, exercise_id, position, start_s, end_s, amplitude, hold_s, wait_s, speed, "
    "trajectory_m, apex_m, hold_m, hold_completion, rom_elevation_deg, rom_plane_deg, rom_plane, "
    "score, score_text, violations, adaptation_log FROM repetitions WHERE exercise_id = ?1 "
    "ORDER BY id";
constexpr std::string_view kSelectEvents =
    "SELECT id, session_id, time_s, kind, detail FROM events WHERE session_id = ?1 ORDER BY id";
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

// Resets a cached statement and clears its bindings when the scope ends, so it holds no read
// lock and no pointer into the caller's strings afterwards.
class StatementUse {
 public:
  explicit StatementUse(sqlite3_stmt* statement) : statement_(statement) {}
  ~StatementUse() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;

 private:
  sqlite3_stmt* statement_;
};

// Binds parameters ?1, ?2, ... in order and remembers the first failure.
class Binder {
 public:
  explicit Binder(sqlite3_stmt* statement) : statement_(statement) {}

  Binder& Int(int64_t value) { return Check(sqlite3_bind_int64(statement_, next_, value)); }
  // NaN (not measured) becomes NULL, which is what SQLite would store for it anyway.
  Binder& Real(double value) {
    if (std::isnan(value)) return Check(sqlite3_bind_null(statement_, next_));
    return Check(sqlite3_bind_double(statement_, next_, value));
  }
  // The text must outlive the statement's use (StatementUse clears the binding).
  Binder& Text(std::string_view value) {
    return Check(sqlite3_bind_text64(statement_, next_, value.data(), value.size(), SQLITE_STATIC,
                                     SQLITE_UTF8));
  }
  bool ok() const { return rc_ == SQLITE_OK; }

 private:
  Binder& Check(int rc) {
    if (rc_ == SQLITE_OK) rc_ = rc;
    ++next_;
    return *this;
  }

  sqlite3_stmt* statement_;
  int next_ = 1;
  int rc_ = SQLITE_OK;
};

std::string ColumnText(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<size_t>(sqlite3_column_bytes(statement, column)));
}

// NULL (a metric not measured) reads back as NaN.
double ColumnReal(sqlite3_stmt* statement, int column) {
  if (sqlite3_column_type(statement, column) == SQLITE_NULL) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return sqlite3_column_double(statement, column);
}

int64_t ColumnInt64(sqlite3_stmt* statement, int column) {
  return static_cast<int64_t>(sqlite3_column_int64(statement, column));
}

int ColumnInt(sqlite3_stmt* statement, int column) {
  return static_cast<int>(sqlite3_column_int64(statement, column));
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
  if (rc == SQLITE_ROW) return ColumnInt64(statement->get(), 0);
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
      return Error{path, 0,
                   "cannot create the directory " + partial.string() + ": " + std::strerror(errno)};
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
      return Error{path, 0,
                   "cannot make " + file + " private (mode 0600): " + std::strerror(errno)};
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
  auto db = OpenSqlite(path, /*create=*/true, vfs);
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
  // crash (NORMAL would). trusted_schema stays on: the schema's CHECK (json_valid(...)) needs
  // it, and only the service user can write the file. A 256 KiB page cache instead of the
  // default 2000 KiB: the loop writes a row every few seconds and reads little, and an appliance
  // that runs for months should not hold 2 MB for it (RELIABILITY.md, "Soak").
  if (auto set = ExecSql(raw, path,
                         "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; "
                         "PRAGMA cache_size = -256;");
      !set) {
    return set.error();
  }
  if (auto made_private = MakeFilesPrivate(path); !made_private) return made_private.error();
  // Up to date (every open but the first after an upgrade): no write lock needed.
  if (*found_version == LatestSchemaVersion()) {
    return SessionStore(path, std::move(*db), LatestSchemaVersion());
  }
  auto version = Migrate(raw, path);
  if (!version) return version.error();
  return SessionStore(path, std::move(*db), *version);
}

SessionStore::SessionStore(std::string path, SqliteDb db, int schema_version)
    : path_(std::move(path)), db_(std::move(db)), schema_version_(schema_version) {}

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
        .Text(session.config_path);
    if (!bind.ok()) return DbError("cannot bind the session");
    if (auto done = StepDone(*statement, "add the session"); !done) return done.error();
    return static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
  });
}

Result<int64_t> SessionStore::BeginExercise(const ExerciseRecord& exercise) {
  return InTransaction("begin an exercise", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertExercise);
    if (!statement) return statement.error();
    const motion::Prescription& p = exercise.prescription;
    Binder bind(*statement);
    bind.Int(exercise.session_id)
        .Int(exercise.index)
        .Text(exercise.name)
        .Text(exercise.demonstration)
        .Real(p.amplitude)
        .Real(p.hold_s)
        .Real(p.wait_s)
        .Real(p.speed)
        .Int(p.repetitions)
        .Int(exercise.sets);
    if (!bind.ok()) return DbError("cannot bind the exercise");
    if (auto done = StepDone(*statement, "add exercise " + std::to_string(exercise.index) +
                                             " to session " + std::to_string(exercise.session_id));
        !done) {
      return done.error();
    }
    return static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
  });
}

Result<int64_t> SessionStore::AddRepetition(const RepetitionRecord& repetition) {
  return InTransaction("add a repetition", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertRepetition);
    if (!statement) return statement.error();
    const RepetitionParameters& p = repetition.parameters;
    const RepetitionMetrics& m = repetition.metrics;
    Binder bind(*statement);
    bind.Int(repetition.exercise_id)
        .Int(repetition.index)
        .Real(repetition.start_s)
        .Real(repetition.end_s)
        .Real(p.amplitude)
        .Real(p.hold_s)
        .Real(p.wait_s)
        .Real(p.speed)
        .Real(m.trajectory_m)
        .Real(m.apex_m)
        .Real(m.hold_m)
        .Real(m.hold_completion)
        .Real(m.rom_elevation_deg)
        .Real(m.rom_plane_deg)
        .Text(m.rom_plane)
        .Real(m.score)
        .Text(m.score_text)
        .Text(m.violations_json)
        .Text(repetition.adaptation_log);
    if (!bind.ok()) return DbError("cannot bind the repetition");
    if (auto done =
            StepDone(*statement, "add repetition " + std::to_string(repetition.index) +
                                     " to exercise " + std::to_string(repetition.exercise_id));
        !done) {
      return done.error();
    }
    return static_cast<int64_t>(sqlite3_last_insert_rowid(db_.get()));
  });
}

Result<int64_t> SessionStore::AddEvent(const EventRecord& event) {
  return InTransaction("add an event", [&]() -> Result<int64_t> {
    auto statement = Statement(kInsertEvent);
    if (!statement) return statement.error();
    Binder bind(*statement);
    bind.Int(event.session_id).Real(event.time_s).Text(event.kind).Text(event.detail);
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
    return session_id;
  });
  if (!ended) return ended.error();
  return {};
}

Result<int> SessionStore::EndOpenSessionsAsInterrupted(const std::string& found_at) {
  auto count = InTransaction("end open sessions", [&]() -> Result<int64_t> {
    auto statement = Statement(kEndOpenSessions);
    if (!statement) return statement.error();
    Binder bind(*statement);
    bind.Text(found_at);
    if (!bind.ok()) return DbError("cannot bind the time");
    if (auto done = StepDone(*statement, "end the open sessions"); !done) return done.error();
    return static_cast<int64_t>(sqlite3_changes(db_.get()));
  });
  if (!count) return count.error();
  return static_cast<int>(*count);
}

Result<std::vector<StoredSession>> SessionStore::Sessions() {
  auto statement = Statement(kSelectSessions);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  std::vector<StoredSession> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    StoredSession session;
    session.id = ColumnInt64(s, 0);
    session.record.patient_id = ColumnText(s, 1);
    session.record.program = ColumnText(s, 2);
    session.record.started = ColumnText(s, 3);
    session.record.clock = ParseClockKind(ColumnText(s, 4)).value_or(ClockKind::kMonotonic);
    session.record.config_path = ColumnText(s, 5);
    if (sqlite3_column_type(s, 7) != SQLITE_NULL) {
      SessionEnd end;
      end.ended = ColumnText(s, 6);
      end.status = ParseSessionStatus(ColumnText(s, 7)).value_or(SessionStatus::kInterrupted);
      end.summary = ColumnText(s, 8);
      session.end = std::move(end);
    }
    out.push_back(std::move(session));
  }
  if (rc != SQLITE_DONE) return DbError("cannot read the sessions");
  return out;
}

Result<std::vector<Stored<ExerciseRecord>>> SessionStore::Exercises(int64_t session_id) {
  auto statement = Statement(kSelectExercises);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!Binder(s).Int(session_id).ok()) return DbError("cannot bind the session id");
  std::vector<Stored<ExerciseRecord>> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    Stored<ExerciseRecord> exercise;
    exercise.id = ColumnInt64(s, 0);
    ExerciseRecord& r = exercise.record;
    r.session_id = ColumnInt64(s, 1);
    r.index = ColumnInt(s, 2);
    r.name = ColumnText(s, 3);
    r.demonstration = ColumnText(s, 4);
    r.prescription.amplitude = ColumnReal(s, 5);
    r.prescription.hold_s = ColumnReal(s, 6);
    r.prescription.wait_s = ColumnReal(s, 7);
    r.prescription.speed = ColumnReal(s, 8);
    r.prescription.repetitions = ColumnInt(s, 9);
    r.sets = ColumnInt(s, 10);
    out.push_back(std::move(exercise));
  }
  if (rc != SQLITE_DONE) {
    return DbError("cannot read the exercises of session " + std::to_string(session_id));
  }
  return out;
}

Result<std::vector<Stored<RepetitionRecord>>> SessionStore::Repetitions(int64_t exercise_id) {
  auto statement = Statement(kSelectRepetitions);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!Binder(s).Int(exercise_id).ok()) return DbError("cannot bind the exercise id");
  std::vector<Stored<RepetitionRecord>> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    Stored<RepetitionRecord> repetition;
    repetition.id = ColumnInt64(s, 0);
    RepetitionRecord& r = repetition.record;
    r.exercise_id = ColumnInt64(s, 1);
    r.index = ColumnInt(s, 2);
    r.start_s = ColumnReal(s, 3);
    r.end_s = ColumnReal(s, 4);
    r.parameters.amplitude = ColumnReal(s, 5);
    r.parameters.hold_s = ColumnReal(s, 6);
    r.parameters.wait_s = ColumnReal(s, 7);
    r.parameters.speed = ColumnReal(s, 8);
    r.metrics.trajectory_m = ColumnReal(s, 9);
    r.metrics.apex_m = ColumnReal(s, 10);
    r.metrics.hold_m = ColumnReal(s, 11);
    r.metrics.hold_completion = ColumnReal(s, 12);
    r.metrics.rom_elevation_deg = ColumnReal(s, 13);
    r.metrics.rom_plane_deg = ColumnReal(s, 14);
    r.metrics.rom_plane = ColumnText(s, 15);
    r.metrics.score = ColumnReal(s, 16);
    r.metrics.score_text = ColumnText(s, 17);
    r.metrics.violations_json = ColumnText(s, 18);
    r.adaptation_log = ColumnText(s, 19);
    out.push_back(std::move(repetition));
  }
  if (rc != SQLITE_DONE) {
    return DbError("cannot read the repetitions of exercise " + std::to_string(exercise_id));
  }
  return out;
}

Result<std::vector<Stored<EventRecord>>> SessionStore::Events(int64_t session_id) {
  auto statement = Statement(kSelectEvents);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!Binder(s).Int(session_id).ok()) return DbError("cannot bind the session id");
  std::vector<Stored<EventRecord>> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    Stored<EventRecord> event;
    event.id = ColumnInt64(s, 0);
    event.record.session_id = ColumnInt64(s, 1);
    event.record.time_s = ColumnReal(s, 2);
    event.record.kind = ColumnText(s, 3);
    event.record.detail = ColumnText(s, 4);
    out.push_back(std::move(event));
  }
  if (rc != SQLITE_DONE) {
    return DbError("cannot read the events of session " + std::to_string(session_id));
  }
  return out;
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
