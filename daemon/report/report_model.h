// The clinician's report as plain data (issue #8): what `vtherapist report` reads from the session
// store, before any summary or formatting. Free of SQLite, so the summaries and writers are
// tested on records built in code.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/session_records.h"

namespace vt::daemon::report {

// One constraint checked over a repetition, as the store's violations JSON holds it.
struct ConstraintWarning {
  std::string joint;      // e.g. "ElbowRight"
  std::string type;       // "point" or "plane"
  std::string reference;  // e.g. "ShoulderRight"
  double max_deviation_m = 0;
  double violated_s = 0;  // seconds over the tolerance
  bool violated = false;  // only violated checks are warnings; the others are kept for context
  std::string reminder;   // what the patient was told, e.g. "Keep your elbow straight"
};

// One performed repetition with the parameters it was played with and its metrics.
struct RepetitionReport {
  int64_t id = 0;
  daemon::RepetitionRecord record;
  std::vector<ConstraintWarning> checks;
  // The therapist's peak shoulder elevation at this repetition's (adapted) amplitude, degrees;
  // nullopt when the demonstration could not be read (ExerciseReport::rom_target_note says why).
  std::optional<double> played_rom_target_deg;
};

// One exercise of a session, its prescription and what was done.
struct ExerciseReport {
  int64_t id = 0;
  daemon::ExerciseRecord record;
  std::vector<RepetitionReport> repetitions;
  // The demonstration's peak shoulder elevation at the prescribed amplitude, degrees: the range
  // of motion the prescription asks for. nullopt when it cannot be derived (see the note).
  std::optional<double> rom_target_deg;
  // Why the target is missing (empty when it is known).
  std::string rom_target_note;
};

// One session with its exercises and events.
struct SessionReport {
  daemon::StoredSession session;
  std::vector<ExerciseReport> exercises;
  std::vector<daemon::Stored<daemon::EventRecord>> events;
};

// Everything a report shows: the sessions of one patient (or of every patient), oldest first.
struct ReportData {
  std::string db_path;
  // The patient asked for; empty for every patient.
  std::string patient_filter;
  int schema_version = 0;
  std::vector<SessionReport> sessions;
};

}  // namespace vt::daemon::report
