// The clinician's report as plain data (issue #8): what `vtherapist report` reads from a unit's
// session store (store_reader.h) or from the clinic hub's database (hub_reader.h), before any
// summary or formatting. Free of SQLite and PostgreSQL, so the summaries and writers are tested
// on records built in code, and both sources share them.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/store/records.h"

namespace vt::daemon::report {

// One performed repetition as the store holds it: the parameters it was played with, its metrics,
// the target range of motion the loop measured it against, its checks and adaptation changes.
struct RepetitionReport {
  int64_t id = 0;
  daemon::RepetitionRecord record;
};

// One exercise of a session, its prescription (with the loop's target range of motion) and what
// was done.
struct ExerciseReport {
  int64_t id = 0;
  daemon::ExerciseRecord record;
  std::vector<RepetitionReport> repetitions;
  // Why record.target_rom_deg is unknown (RomTargetNote; empty when it is known).
  std::string rom_target_note;
};

// A stored target range of motion, degrees; nullopt when it is not known (NaN in the store).
inline std::optional<double> KnownDeg(double deg) {
  return std::isnan(deg) ? std::nullopt : std::optional<double>(deg);
}

// Why an exercise's target range of motion is missing (empty when it is known), for a database
// whose file had schema version `file_schema_version`.
std::string RomTargetNote(const ExerciseReport& exercise, int file_schema_version);

// What the adaptation decided after a repetition, one line each, as the loop logged it.
std::vector<std::string> AdaptationLines(const RepetitionRecord& repetition);

// One session with its exercises and events.
struct SessionReport {
  daemon::StoredSession session;
  std::vector<ExerciseReport> exercises;
  std::vector<daemon::Stored<daemon::EventRecord>> events;
  // The clinic and the unit that recorded it, in a report across units (hub_reader.h); empty in
  // a unit's own report, whose database does not know them.
  std::string site;
  std::string unit;
};

// Everything a report shows: the sessions of one patient (or of every patient), oldest first.
struct ReportData {
  // The database read: a session database's path, or the hub's URI without its password.
  std::string db_path;
  // The patient asked for; empty for every patient.
  std::string patient_filter;
  // The schema version of the file (an older one was read through a migration in memory), or of
  // the hub's database.
  int schema_version = 0;
  std::vector<SessionReport> sessions;
};

}  // namespace vt::daemon::report
