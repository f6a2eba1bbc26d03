#include "daemon/store/schema.h"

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

// The whole repetition as the loop measured it (issue #22): the target range of motion the
// patient was measured against (and the exercise's, at the prescribed amplitude), whether it was
// tracked enough to judge, each constraint check and each adaptation change as rows. The older
// text columns move into the new tables: a violations array becomes its checks, each line of an
// adaptation log a change whose reason is that line (parameter '' and no values, since the text
// cannot be split into them safely). Then the text columns go.
constexpr const char* kVersion4 = R"sql(
ALTER TABLE exercises ADD COLUMN target_rom_deg REAL;
ALTER TABLE repetitions ADD COLUMN tracked INTEGER NOT NULL DEFAULT 1 CHECK (tracked IN (0, 1));
ALTER TABLE repetitions ADD COLUMN target_rom_deg REAL;
CREATE TABLE constraint_checks (
  id INTEGER PRIMARY KEY,
  repetition_id INTEGER NOT NULL REFERENCES repetitions (id),
  position INTEGER NOT NULL,
  joint TEXT NOT NULL,
  type TEXT NOT NULL,
  reference TEXT NOT NULL,
  max_deviation_m REAL,
  violated_s REAL NOT NULL,
  violated INTEGER NOT NULL CHECK (violated IN (0, 1)),
  reminder TEXT NOT NULL
) STRICT;
CREATE INDEX constraint_checks_by_repetition ON constraint_checks (repetition_id, position);
CREATE TABLE adaptation_changes (
  id INTEGER PRIMARY KEY,
  repetition_id INTEGER NOT NULL REFERENCES repetitions (id),
  position INTEGER NOT NULL,
  parameter TEXT NOT NULL,
  from_value REAL,
  to_value REAL,
  reason TEXT NOT NULL
) STRICT;
CREATE INDEX adaptation_changes_by_repetition ON adaptation_changes (repetition_id, position);
INSERT INTO constraint_checks (repetition_id, position, joint, type, reference, max_deviation_m,
                               violated_s, violated, reminder)
  SELECT r.id, c.key,
         coalesce(CAST(json_extract(c.value, '$.joint') AS TEXT), ''),
         coalesce(CAST(json_extract(c.value, '$.type') AS TEXT), ''),
         coalesce(CAST(json_extract(c.value, '$.reference') AS TEXT), ''),
         CAST(json_extract(c.value, '$.max_deviation_m') AS REAL),
         coalesce(CAST(json_extract(c.value, '$.violated_s') AS REAL), 0.0),
         CASE WHEN json_extract(c.value, '$.violated') IN (1, 'true') THEN 1 ELSE 0 END,
         coalesce(CAST(json_extract(c.value, '$.reminder') AS TEXT), '')
  FROM repetitions AS r, json_each(r.violations) AS c
  WHERE json_type(r.violations) = 'array' AND c.type = 'object';
WITH RECURSIVE lines (repetition_id, position, line, rest) AS (
  SELECT id, -1, NULL, adaptation_log || char(10) FROM repetitions
  UNION ALL
  SELECT repetition_id, position + 1, substr(rest, 1, instr(rest, char(10)) - 1),
         substr(rest, instr(rest, char(10)) + 1)
  FROM lines WHERE rest <> '')
INSERT INTO adaptation_changes (repetition_id, position, parameter, reason)
  SELECT repetition_id, position, '', line FROM lines WHERE line IS NOT NULL AND line <> '';
ALTER TABLE repetitions DROP COLUMN violations;
ALTER TABLE repetitions DROP COLUMN adaptation_log;
)sql";

// Results leave the unit (issue #23). The session's clock at its start, so a repetition's times
// (on that clock) can be placed on the wall clock. The outbox: one row per resource to send,
// written in the transaction of its record; AUTOINCREMENT so a sequence number is never reused
// once the uplink has deleted a row. outbox_state counts what waits (kept by triggers, so neither
// the service nor the uplink counts a table of many large rows) and what was refused when full.
constexpr const char* kVersion5 = R"sql(
ALTER TABLE sessions ADD COLUMN start_s REAL;
CREATE TABLE outbox (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  resource_type TEXT NOT NULL,
  resource_id TEXT NOT NULL,
  payload TEXT NOT NULL,
  created TEXT NOT NULL
) STRICT;
CREATE TABLE outbox_state (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  pending INTEGER NOT NULL,
  refused INTEGER NOT NULL
) STRICT;
INSERT INTO outbox_state (id, pending, refused) VALUES (1, 0, 0);
CREATE TRIGGER outbox_row_added AFTER INSERT ON outbox
  BEGIN UPDATE outbox_state SET pending = pending + 1 WHERE id = 1; END;
CREATE TRIGGER outbox_row_sent AFTER DELETE ON outbox
  BEGIN UPDATE outbox_state SET pending = pending - 1 WHERE id = 1; END;
)sql";

constexpr std::array<SchemaMigration, 5> kMigrations = {{
    {1, kVersion1},
    {2, kVersion2},
    {3, kVersion3},
    {4, kVersion4},
    {5, kVersion5},
}};

}  // namespace

std::span<const SchemaMigration> SchemaMigrations() { return kMigrations; }

int LatestSchemaVersion() { return kMigrations.back().version; }

}  // namespace vt::daemon
