// What the session store keeps (DESIGN.md, "Session results are an SQLite database"): plain
// records of a session, its exercises, each repetition's parameters and metrics, and events.
// Never an image: nothing here can hold depth or colour pixels.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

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
};

// The parameters one repetition was played with (after adaptation; the paper's a, h, w, s).
struct RepetitionParameters {
  double amplitude = 1.0;  // (0, 1]
  double hold_s = 0.0;     // seconds, >= 0
  double wait_s = 0.0;     // seconds, >= 0
  double speed = 1.0;      // multiplier, > 0
};

// Compliance of one performed repetition. A metric that could not be measured is NaN (stored as
// SQL NULL and read back as NaN).
struct RepetitionMetrics {
  double trajectory_m = 0.0;       // mean end-effector distance to the exercise, metres
  double apex_m = 0.0;             // distance at the apex, metres
  double hold_m = 0.0;             // mean distance during the hold, metres
  double hold_completion = 0.0;    // fraction of the prescribed hold held, [0, 1]
  double rom_elevation_deg = 0.0;  // range of motion: arm elevation reached, degrees
  double rom_plane_deg = 0.0;      // range of motion: angle within the plane, degrees
  std::string rom_plane;           // the plane's name ("sagittal", "frontal", ...)
  double score = 0.0;              // [0, 100]
  std::string score_text;          // what the patient was shown ("Good!")
  // The constraint violations as a JSON array (kept as the caller wrote it; must be valid JSON).
  std::string violations_json = "[]";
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
  // What the adaptation changed for the next repetition and why (free text).
  std::string adaptation_log;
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
