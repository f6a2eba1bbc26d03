#include "daemon/store/sqlite_handle.h"

#include <sqlite3.h>

namespace vt::daemon {

void CloseSqlite(sqlite3* db) { sqlite3_close_v2(db); }

void FinalizeSqlite(sqlite3_stmt* statement) { sqlite3_finalize(statement); }

Error SqliteError(sqlite3* db, const std::string& path, const std::string& what) {
  const char* message = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
  return Error{path, 0, what + ": " + message};
}

Result<SqliteDb> OpenSqlite(const std::string& path, SqliteOpenMode mode, const std::string& vfs,
                            const std::string& what) {
  sqlite3* raw = nullptr;
  int flags = SQLITE_OPEN_NOMUTEX;
  flags |= mode == SqliteOpenMode::kReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == SqliteOpenMode::kCreate) flags |= SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, vfs.empty() ? nullptr : vfs.c_str());
  // sqlite3_open_v2 hands back a handle even on failure (it carries the message); own it first.
  SqliteDb db(raw);
  if (rc != SQLITE_OK) return SqliteError(db.get(), path, what);
  sqlite3_extended_result_codes(db.get(), 1);
  return db;
}

Status ExecSql(sqlite3* db, const std::string& path, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string reason = message != nullptr ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    return Error{path, 0, reason};
  }
  return {};
}

Result<SqliteStatement> PrepareSql(sqlite3* db, const std::string& path, const std::string& sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v3(db, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                         &raw, nullptr) != SQLITE_OK) {
    return SqliteError(db, path, "cannot prepare \"" + sql + "\"");
  }
  return SqliteStatement(raw);
}

}  // namespace vt::daemon
