// What the session store keeps (DESIGN.md, "Session results are an SQLite database"): plain
// records of a session, its exercises, each repetition as the loop measured it (parameters,
// metrics, the target range of motion, every constraint check, every adaptation change), and
// events. Never an image: nothing here can hold depth or colour pixels.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/parameterized_player.h"

namespace vt::daemon {

// The clock a session's times (time_s, start_s, end_s) are read from.
enum class ClockKind { kMonotonic, kVirtual };
// "monotonic" or "virtual", the text stored in the database.
constexpr std::string_view ClockKindName(ClockKind kind) {
  return kind == ClockKind::kVirtual ? "virtual" : "monotonic";
}
// The kind named by `name` (as ClockKindName writes it), or nullopt.
constexpr std::optional<ClockKind> ParseClockKind(std::string_view name) {
  for (ClockKind kind : {ClockKind::kMonotonic, ClockKind::kVirtual}) {
    if (ClockKindName(kind) == name) return kind;
  }
  return std::nullopt;
}

// How a session ended.
enum class SessionStatus {
  kCompleted,    // every prescribed repetition was done
  kStopped,      // the patient or the service stopped it
  kInterrupted,  // the service died during it (power cut, crash), found at the next start
};
// "completed", "stopped" or "interrupted", the text stored in the database.
constexpr std::string_view SessionStatusName(SessionStatus status) {
  switch (status) {
    case SessionStatus::kCompleted:
      return "completed";
    case SessionStatus::kStopped:
      return "stopped";
    case SessionStatus::kInterrupted:
      return "interrupted";
  }
  return "completed";
}
// The status named by `name` (as SessionStatusName writes it), or nullopt.
constexpr std::optional<SessionStatus> ParseSessionStatus(std::string_view name) {
  for (SessionStatus status :
       {SessionStatus::kCompleted, SessionStatus::kStopped, SessionStatus::kInterrupted}) {
    if (SessionStatusName(status) == name) return status;
  }
  return std::nullopt;
}

// A session as it begins.
struct SessionRecord {
  std::string patient_id;
  // The name of the program (list of exercises) the patient follows.
  std::string program;
  // Wall-clock start, ISO-8601 with offset ("2024-05-01T09:30:00+02:00"); passed in, since the
  // store reads no clock.
  std::string started;
  ClockKind clock = ClockKind::kMonotonic;
  // The configuration file the service ran with.
  std::string config_path;
  // The session's clock (`clock`) when it began, seconds: what its repetitions' start_s and
  // end_s are read against to place them on the wall clock (`started` plus the difference). NaN
  // when unknown (stored before schema version 5).
  double start_s = std::numeric_limits<double>::quiet_NaN();
};

// How a session ended.
struct SessionEnd {
  // Wall-clock end, ISO-8601 with offset.
  std::string ended;
  SessionStatus status = SessionStatus::kCompleted;
  // Free text for the clinician ("10 of 10 repetitions, mean score 84").
  std::string summary;
};

// One exercise of a session's program, as prescribed.
struct ExerciseRecord {
  int64_t session_id = 0;
  // 0-based position of the exercise in the program.
  int index = 0;
  std::string name;
  // The demonstration file (BVH or skeleton-stream CSV) the therapist recorded.
  std::string demonstration;
  // Amplitude in (0, 1], hold and wait in seconds, speed multiplier, repetitions >= 1 (per set).
  motion::Prescription prescription;
  // Sets of those repetitions, >= 1.
  int sets = 1;
  // The therapist's peak shoulder elevation over one repetition at the prescribed amplitude, as
  // the loop prepared the exercise (after the clinician's constraint correction), degrees: the
  // range of motion the prescription asks for. NaN when unknown (the demonstrated arm is never
  // tracked, or the exercise was stored before schema version 4).
  double target_rom_deg = std::numeric_limits<double>::quiet_NaN();
};

// The parameters one repetition was played with (after adaptation; the paper's a, h, w, s).
struct RepetitionParameters {
  double amplitude = 1.0;  // (0, 1]
  double hold_s = 0.0;     // seconds, >= 0
  double wait_s = 0.0;     // seconds, >= 0
  double speed = 1.0;      // multiplier, > 0
};

// One constraint checked over a repetition (motion::ConstraintResult).
struct ConstraintCheckRecord {
  std::string joint;      // the patient's joint, e.g. "ElbowRight"
  std::string type;       // "point" or "plane"
  std::string reference;  // its frame of reference, e.g. "ShoulderRight"
  double max_deviation_m = 0.0;
  double violated_s = 0.0;  // seconds over the tolerance
  bool violated = false;    // only violated checks are warnings; the others are kept for context
  std::string reminder;     // what the patient was told, e.g. "Keep your elbow straight"

  bool operator==(const ConstraintCheckRecord&) const = default;
};

// One parameter the adaptation changed for the next repetition (motion::ParameterChange).
struct AdaptationChangeRecord {
  // "amplitude", "hold", "speed" or "wait". Empty for a line of the free-text log that a
  // database written before schema version 4 kept instead (then only `reason` is set: the line).
  std::string parameter;
  double from = std::numeric_limits<double>::quiet_NaN();
  double to = std::numeric_limits<double>::quiet_NaN();
  std::string reason;

  bool operator==(const AdaptationChangeRecord&) const = default;
};

// Compliance of one performed repetition. A metric that could not be measured is NaN (stored as
// SQL NULL and read back as NaN).
struct RepetitionMetrics {
  // Enough of the repetition was tracked to judge it (motion::RepetitionMetrics::valid); the
  // adaptation changed nothing after one that was not. Stored before schema version 4: true.
  bool tracked = true;
  double trajectory_m = 0.0;       // mean end-effector distance to the exercise, metres
  double apex_m = 0.0;             // distance at the apex, metres
  double hold_m = 0.0;             // maximum distance from the hold point during the hold, metres
  double hold_completion = 0.0;    // fraction of the prescribed hold held, [0, 1]
  double rom_elevation_deg = 0.0;  // range of motion: arm elevation reached, degrees
  double rom_plane_deg = 0.0;      // range of motion: angle within the plane, degrees
  std::string rom_plane;           // the plane's name ("sagittal", "frontal", ...)
  double score = 0.0;              // [0, 100]
  std::string score_text;          // what the patient was shown ("Good!")
  // The therapist's peak shoulder elevation during this repetition as the loop played it (at its
  // adapted amplitude): the target the patient's rom_elevation_deg was measured against,
  // degrees. NaN when unknown (stored before schema version 4).
  double target_rom_deg = std::numeric_limits<double>::quiet_NaN();
  // Every constraint checked, in the order the exercise lists them.
  std::vector<ConstraintCheckRecord> checks;
};

// One performed repetition of an exercise.
struct RepetitionRecord {
  int64_t exercise_id = 0;
  // 0-based repetition number within the exercise.
  int index = 0;
  // Start and end on the session's clock, seconds.
  double start_s = 0.0;
  double end_s = 0.0;
  RepetitionParameters parameters;
  RepetitionMetrics metrics;
  // What the adaptation changed for the next repetition and why, in the order it decided.
  std::vector<AdaptationChangeRecord> adaptation;
};

// Something that happened during a session.
struct EventRecord {
  int64_t session_id = 0;
  // On the session's clock, seconds.
  double time_s = 0.0;
  // "state" (state machine changes), "fault" (a device failed or came back), "button", ...
  std::string kind;
  std::string detail;
};

// A record read back with the id the store gave it.
template <typename Record>
struct Stored {
  int64_t id = 0;
  Record record;
};

// A session read back: its start, and its end once it ended.
struct StoredSession {
  int64_t id = 0;
  SessionRecord record;
  std::optional<SessionEnd> end;
};

}  // namespace vt::daemon
