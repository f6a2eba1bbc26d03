// The scope of one use of a cached prepared statement. Private to the store (session_store.cc and
// outbox_store.cc).
#pragma once

#include <sqlite3.h>

namespace vt::daemon {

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

}  // namespace vt::daemon
