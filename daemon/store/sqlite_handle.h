// Owners of SQLite's C handles (STYLE.md, libgpiod: C handles are owned by std::unique_ptr with a
// deleter, base/c_handle.h), and the few calls every user of a connection needs. SQLite's header
// stays in the .cc files, so what includes this sees only the opaque handle types.
#pragma once

#include <memory>
#include <string>

#include "base/c_handle.h"
#include "base/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace vt::daemon {

// Closes a connection with sqlite3_close_v2, which also waits for statements still alive.
void CloseSqlite(sqlite3* db);
// Finalizes a prepared statement.
void FinalizeSqlite(sqlite3_stmt* statement);

// An open connection; null after a move.
using SqliteDb = CHandle<sqlite3, CloseSqlite>;
// A prepared statement; it must be destroyed before its connection (declare it after the SqliteDb
// it belongs to, so members are destroyed in the right order).
using SqliteStatement = CHandle<sqlite3_stmt, FinalizeSqlite>;

// How OpenSqlite opens a database.
enum class SqliteOpenMode {
  kReadWrite,  // an existing database, read-write
  kCreate,     // read-write, created when missing
  kReadOnly,   // an existing database, never written
};

// Opens `path` as `mode` says, with extended result codes on, through the SQLite VFS named `vfs`
// (empty: the default one). The error names `path` and reads "`what`: <SQLite's message>".
Result<SqliteDb> OpenSqlite(const std::string& path, SqliteOpenMode mode,
                            const std::string& vfs = "",
                            const std::string& what = "cannot open the database");

// Runs `sql` (one or more statements, no results wanted). The error names `path` (the database
// file, for the message) and SQLite's message.
Status ExecSql(sqlite3* db, const std::string& path, const std::string& sql);

// Prepares one statement that lives long (SQLITE_PREPARE_PERSISTENT).
Result<SqliteStatement> PrepareSql(sqlite3* db, const std::string& path, const std::string& sql);

// An Error for `path` whose reason is "`what`: <SQLite's current message for db>".
Error SqliteError(sqlite3* db, const std::string& path, const std::string& what);

}  // namespace vt::daemon
