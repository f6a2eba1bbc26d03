// The session database's schema as a list of migrations (DESIGN.md, "Session results are an
// SQLite database"). PRAGMA user_version holds the number of migrations applied; the store
// applies the missing ones at open, each in its own transaction.
#pragma once

#include <cstdint>
#include <span>

namespace vt::daemon {

// PRAGMA application_id of a session database ("VTHR"), so another program's SQLite file is
// refused instead of being migrated.
inline constexpr int32_t kSessionDbApplicationId = 0x56544852;

// One step of the schema's history: `sql` takes a database from `version` - 1 to `version`.
struct SchemaMigration {
  int version = 0;
  const char* sql = nullptr;
};

// Every migration, oldest first, versions 1, 2, ... without gaps. Append only: a step that has
// shipped never changes, since databases in the field were built by it.
std::span<const SchemaMigration> SchemaMigrations();

// The version a database has once every migration is applied (the last step's), >= 1.
int LatestSchemaVersion();

}  // namespace vt::daemon
