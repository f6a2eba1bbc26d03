#include "daemon/report/store_reader.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

#include "daemon/core/sqlite_handle.h"
#include "daemon/core/store_schema.h"

namespace vt::daemon::report {
namespace {

// How long a read waits for the service's write transaction to finish, milliseconds.
constexpr int kBusyTimeoutMs = 5000;

// One prepared statement and its rows.
class Query {
 public:
  static Result<Query> Prepare(sqlite3* db, const std::string& path, const char* sql) {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) {
      return SqliteError(db, path, "cannot read the session database");
    }
    return Query(db, path, SqliteStatement(raw));
  }
  sqlite3_stmt* get() const { return statement_.get(); }
  // True with a row, false when done; an error on failure.
  Result<bool> Next() {
    const int rc = sqlite3_step(statement_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    return SqliteError(db_, path_, "cannot read the session database");
  }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(get(), column);
    if (text == nullptr) return {};
    return std::string(reinterpret_cast<const char*>(text),
                       static_cast<size_t>(sqlite3_column_bytes(get(), column)));
  }
  // SQL NULL (a metric not measured) reads as NaN, as the store writes it.
  double Real(int column) const {
    if (sqlite3_column_type(get(), column) == SQLITE_NULL) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return sqlite3_column_double(get(), column);
  }
  int64_t Int64(int column) const { return sqlite3_column_int64(get(), column); }
  int Int(int column) const { return static_cast<int>(sqlite3_column_int64(get(), column)); }
  bool IsNull(int column) const { return sqlite3_column_type(get(), column) == SQLITE_NULL; }

 private:
  Query(sqlite3* db, std::string path, SqliteStatement statement)
      : db_(db), path_(std::move(path)), statement_(std::move(statement)) {}
  sqlite3* db_;
  std::string path_;
  SqliteStatement statement_;
};

Result<int64_t> PragmaInt(sqlite3* db, const std::string& path, const char* sql) {
  auto query = Query::Prepare(db, path, sql);
  if (!query) return query.error();
  auto row = query->Next();
  if (!row) return row.error();
  return *row ? query->Int64(0) : int64_t{0};
}

// Opens `path` read-only (never creating it) and checks it is a session database this program
// can read.
Result<SqliteDb> OpenReadOnly(const std::string& path, int* schema_version) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    return Error{path, 0, std::string("cannot open the session database: ") + std::strerror(errno)};
  }
  if (!S_ISREG(info.st_mode)) return Error{path, 0, "not a regular file"};
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
  SqliteDb db(raw);  // owned even on failure, since it carries the message
  if (rc != SQLITE_OK) return SqliteError(db.get(), path, "cannot open the session database");
  sqlite3_extended_result_codes(db.get(), 1);
  sqlite3_busy_timeout(db.get(), kBusyTimeoutMs);
  // The first read parses the header: a file that is not SQLite fails here.
  auto application_id = PragmaInt(db.get(), path, "PRAGMA application_id");
  if (!application_id) {
    return Error{path, 0,
                 "not a vtherapist session database (" + application_id.error().reason + ")"};
  }
  if (*application_id != kSessionDbApplicationId) {
    return Error{path, 0,
                 "not a vtherapist session database (SQLite application_id " +
                     std::to_string(*application_id) + ")"};
  }
  auto version = PragmaInt(db.get(), path, "PRAGMA user_version");
  if (!version) return version.error();
  if (*version < 1) return Error{path, 0, "a vtherapist session database without a schema"};
  if (*version > LatestSchemaVersion()) {
    return Error{path, 0,
                 "the session database has schema version " + std::to_string(*version) +
                     ", newer than this program's " + std::to_string(LatestSchemaVersion()) +
                     "; run a newer vtherapist"};
  }
  *schema_version = static_cast<int>(*version);
  return db;
}

Result<std::vector<SessionReport>> ReadSessions(sqlite3* db, const std::string& path,
                                                const std::string& patient) {
  auto query = Query::Prepare(
      db, path,
      "SELECT id, patient_id, program, started, clock, config_path, ended, status, summary "
      "FROM sessions WHERE ?1 = '' OR patient_id = ?1 ORDER BY started, id");
  if (!query) return query.error();
  sqlite3_bind_text(query->get(), 1, patient.c_str(), static_cast<int>(patient.size()),
                    SQLITE_TRANSIENT);
  std::vector<SessionReport> out;
  for (;;) {
    auto row = query->Next();
    if (!row) return row.error();
    if (!*row) break;
    SessionReport report;
    StoredSession& s = report.session;
    s.id = query->Int64(0);
    s.record.patient_id = query->Text(1);
    s.record.program = query->Text(2);
    s.record.started = query->Text(3);
    s.record.clock = ParseClockKind(query->Text(4)).value_or(ClockKind::kMonotonic);
    s.record.config_path = query->Text(5);
    if (!query->IsNull(7)) {
      SessionEnd end;
      end.ended = query->Text(6);
      end.status = ParseSessionStatus(query->Text(7)).value_or(SessionStatus::kInterrupted);
      end.summary = query->Text(8);
      s.end = std::move(end);
    }
    out.push_back(std::move(report));
  }
  return out;
}

// Sets are stored from schema version 3; before, every exercise had one set.
Status ReadExercises(sqlite3* db, const std::string& path, int schema_version,
                     SessionReport* session) {
  const std::string sql = std::string("SELECT id, position, name, demonstration, amplitude, ") +
                          "hold_s, wait_s, speed, repetitions, " +
                          (schema_version >= 3 ? "sets" : "1") +
                          " FROM exercises WHERE session_id = ?1 ORDER BY position, id";
  auto query = Query::Prepare(db, path, sql.c_str());
  if (!query) return query.error();
  sqlite3_bind_int64(query->get(), 1, session->session.id);
  for (;;) {
    auto row = query->Next();
    if (!row) return row.error();
    if (!*row) return {};
    ExerciseReport exercise;
    exercise.id = query->Int64(0);
    ExerciseRecord& r = exercise.record;
    r.session_id = session->session.id;
    r.index = query->Int(1);
    r.name = query->Text(2);
    r.demonstration = query->Text(3);
    r.prescription.amplitude = query->Real(4);
    r.prescription.hold_s = query->Real(5);
    r.prescription.wait_s = query->Real(6);
    r.prescription.speed = query->Real(7);
    r.prescription.repetitions = query->Int(8);
    r.sets = query->Int(9);
    session->exercises.push_back(std::move(exercise));
  }
}

Status ReadRepetitions(sqlite3* db, const std::string& path, ExerciseReport* exercise) {
  auto query = Query::Prepare(
      db, path,
      "SELECT id, position, start_s, end_s, amplitude, hold_s, wait_s, speed, trajectory_m, "
      "apex_m, hold_m, hold_completion, rom_elevation_deg, rom_plane_deg, rom_plane, score, "
      "score_text, violations, adaptation_log FROM repetitions WHERE exercise_id = ?1 "
      "ORDER BY position, id");
  if (!query) return query.error();
  sqlite3_bind_int64(query->get(), 1, exercise->id);
  for (;;) {
    auto row = query->Next();
    if (!row) return row.error();
    if (!*row) return {};
    RepetitionReport rep;
    rep.id = query->Int64(0);
    RepetitionRecord& r = rep.record;
    r.exercise_id = exercise->id;
    r.index = query->Int(1);
    r.start_s = query->Real(2);
    r.end_s = query->Real(3);
    r.parameters = {query->Real(4), query->Real(5), query->Real(6), query->Real(7)};
    r.metrics.trajectory_m = query->Real(8);
    r.metrics.apex_m = query->Real(9);
    r.metrics.hold_m = query->Real(10);
    r.metrics.hold_completion = query->Real(11);
    r.metrics.rom_elevation_deg = query->Real(12);
    r.metrics.rom_plane_deg = query->Real(13);
    r.metrics.rom_plane = query->Text(14);
    r.metrics.score = query->Real(15);
    r.metrics.score_text = query->Text(16);
    r.metrics.violations_json = query->Text(17);
    r.adaptation_log = query->Text(18);
    auto checks = ParseViolations(r.metrics.violations_json, path);
    if (!checks) {
      return Error{path, 0, "repetition " + std::to_string(rep.id) + ": " + checks.error().reason};
    }
    rep.checks = std::move(*checks);
    exercise->repetitions.push_back(std::move(rep));
  }
}

Status ReadEvents(sqlite3* db, const std::string& path, SessionReport* session) {
  auto query = Query::Prepare(db, path,
                              "SELECT id, time_s, kind, detail FROM events WHERE session_id = ?1 "
                              "ORDER BY time_s, id");
  if (!query) return query.error();
  sqlite3_bind_int64(query->get(), 1, session->session.id);
  for (;;) {
    auto row = query->Next();
    if (!row) return row.error();
    if (!*row) return {};
    Stored<EventRecord> event;
    event.id = query->Int64(0);
    event.record = {session->session.id, query->Real(1), query->Text(2), query->Text(3)};
    session->events.push_back(std::move(event));
  }
}

}  // namespace

Result<std::vector<ConstraintWarning>> ParseViolations(const std::string& json,
                                                       const std::string& file) {
  const nlohmann::json parsed = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_array()) return Error{file, 0, "the violations are not a JSON array"};
  std::vector<ConstraintWarning> out;
  try {
    for (const nlohmann::json& item : parsed) {
      if (!item.is_object()) return Error{file, 0, "a violation is not a JSON object"};
      ConstraintWarning w;
      // value() with defaults: an older writer may leave out a field; the rest is still worth
      // showing. A field of the wrong type throws, and is refused below.
      w.joint = item.value("joint", std::string());
      w.type = item.value("type", std::string());
      w.reference = item.value("reference", std::string());
      w.max_deviation_m = item.value("max_deviation_m", std::nan(""));
      w.violated_s = item.value("violated_s", 0.0);
      w.violated = item.value("violated", false);
      w.reminder = item.value("reminder", std::string());
      out.push_back(std::move(w));
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{file, 0, std::string("a violation has a field of the wrong type: ") + e.what()};
  }
  return out;
}

Result<ReportData> ReadStore(const std::string& path, const std::string& patient) {
  if (path.empty()) return Error{"", 0, "the session database path is empty"};
  ReportData data;
  data.db_path = path;
  data.patient_filter = patient;
  auto db = OpenReadOnly(path, &data.schema_version);
  if (!db) return db.error();
  sqlite3* raw = db->get();
  // One read transaction, so a session the service is writing is seen whole or as it was.
  if (auto begun = ExecSql(raw, path, "BEGIN"); !begun) return begun.error();
  auto sessions = ReadSessions(raw, path, patient);
  if (!sessions) return sessions.error();
  data.sessions = std::move(*sessions);
  for (SessionReport& session : data.sessions) {
    if (auto ok = ReadExercises(raw, path, data.schema_version, &session); !ok) return ok.error();
    for (ExerciseReport& exercise : session.exercises) {
      if (auto ok = ReadRepetitions(raw, path, &exercise); !ok) return ok.error();
    }
    if (auto ok = ReadEvents(raw, path, &session); !ok) return ok.error();
  }
  (void)ExecSql(raw, path, "COMMIT");
  return data;
}

}  // namespace vt::daemon::report
