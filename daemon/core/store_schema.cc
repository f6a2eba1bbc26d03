#include "daemon/core/store_schema.h"

#include <array>

namespace vt::daemon {
namespace {

// Tables are STRICT so a wrongly typed value is refused instead of stored. Metrics may be NULL
// (not measured); ranges are not CHECKed, so a score of 100.0000001 is kept rather than losing
// the repetition it belongs to.
constexpr const char* kVersion1 = R"sql(
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY,
  patient_id TEXT NOT NULL,
  program TEXT NOT NULL,
  started TEXT NOT NULL,
  clock TEXT NOT NULL CHECK (clock IN ('monotonic', 'virtual')),
  config_path TEXT NOT NULL,
  ended TEXT,
  status TEXT CHECK (status IN ('completed', 'stopped', 'interrupted')),
  summary TEXT
) STRICT;
CREATE TABLE exercises (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions (id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  demonstration TEXT NOT NULL,
  amplitude REAL NOT NULL,
  hold_s REAL NOT NULL,
  wait_s REAL NOT NULL,
  speed REAL NOT NULL,
  repetitions INTEGER NOT NULL
) STRICT;
CREATE TABLE repetitions (
  id INTEGER PRIMARY KEY,
  exercise_id INTEGER NOT NULL REFERENCES exercises (id),
  position INTEGER NOT NULL,
  start_s REAL NOT NULL,
  end_s REAL NOT NULL,
  amplitude REAL NOT NULL,
  hold_s REAL NOT NULL,
  wait_s REAL NOT NULL,
  speed REAL NOT NULL,
  trajectory_m REAL,
  apex_m REAL,
  hold_m REAL,
  hold_completion REAL,
  rom_elevation_deg REAL,
  rom_plane_deg REAL,
  rom_plane TEXT NOT NULL,
  score REAL,
  score_text TEXT NOT NULL,
  violations TEXT NOT NULL CHECK (json_valid(violations)),
  adaptation_log TEXT NOT NULL
) STRICT;
CREATE TABLE events (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions (id),
  time_s REAL NOT NULL,
  kind TEXT NOT NULL,
  detail TEXT NOT NULL
) STRICT;
)sql";

// The look-ups the report makes (a patient's sessions, a session's exercises and events, an
// exercise's repetitions), which also index the foreign keys' child columns.
constexpr const char* kVersion2 = R"sql(
CREATE INDEX sessions_by_patient ON sessions (patient_id, started);
CREATE INDEX exercises_by_session ON exercises (session_id, position);
CREATE INDEX repetitions_by_exercise ON repetitions (exercise_id, position);
CREATE INDEX events_by_session ON events (session_id, time_s);
)sql";

// How many sets of the repetitions the program prescribed, so a report compares what was done
// with repetitions x sets. Sessions stored before it had one set.
constexpr const char* kVersion3 = R"sql(
ALTER TABLE exercises ADD COLUMN sets INTEGER NOT NULL DEFAULT 1 CHECK (sets >= 1);
)sql";

constexpr std::array<SchemaMigration, 3> kMigrations = {{
    {1, kVersion1},
    {2, kVersion2},
    {3, kVersion3},
}};

}  // namespace

std::span<const SchemaMigration> SchemaMigrations() { return kMigrations; }

int LatestSchemaVersion() { return kMigrations.back().version; }

}  // namespace vt::daemon
