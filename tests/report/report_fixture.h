// Report model records built in code, and a session database written through the real
// SessionStore, for the report's tests.
#pragma once

#include <cmath>
#include <string>

#include "daemon/report/report_model.h"
#include "daemon/store/session_store.h"
#include "test_support.h"

namespace vt::daemon::report::test {

// The shipped demonstration the daemon's main job plays (config/vtherapist.toml).
inline std::string ShippedDemonstration() {
  return vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv";
}

// A repetition `index` (0-based) played at `amplitude` with `score`; `warn` adds one violated
// elbow check.
inline RepetitionRecord MakeRepetition(int64_t exercise_id, int index, double amplitude,
                                       double score, bool warn) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = index;
  r.start_s = 10.0 * index;
  r.end_s = 10.0 * index + 7.5;
  r.parameters = {amplitude, 2.0 - 0.25 * index, 3.0 + 0.5 * index, 1.0 - 0.05 * index};
  r.metrics.trajectory_m = 0.05;
  r.metrics.apex_m = 0.04;
  r.metrics.hold_m = 0.03;
  r.metrics.hold_completion = 0.9;
  r.metrics.rom_elevation_deg = 70.0 + 5 * index;
  r.metrics.rom_plane_deg = 10;
  r.metrics.rom_plane = "abduction";
  r.metrics.score = score;
  r.metrics.score_text = "Good!";
  r.metrics.target_rom_deg = 88.0 - 3 * index;
  r.metrics.checks = {{"ElbowRight", "point", "ShoulderRight", 0.09, warn ? 1.5 : 0.0, warn,
                       "Keep your elbow straight"}};
  if (index == 0) {
    r.adaptation = {{"amplitude", 0.9, 0.85, "apex missed by 9 cm"}, {"wait", 3, 3.5, "slow"}};
  }
  return r;
}

// Writes, through SessionStore, sessions of "p1" on 2024-05-01 (completed, 3 repetitions of the
// shipped exercise, one warning) and 2024-05-15 (stopped after 1) and one of "p2" on
// 2024-05-02 with an unscored repetition. Returns the store's error, if any.
inline Status WriteSampleStore(const std::string& path) {
  auto store = SessionStore::Open(path);
  if (!store) return store.error();
  struct Plan {
    const char* patient;
    const char* started;
    int reps;
    SessionStatus status;
  };
  const Plan plans[] = {{"p1", "2024-05-01T09:30:00+02:00", 3, SessionStatus::kCompleted},
                        {"p2", "2024-05-02T10:00:00+02:00", 1, SessionStatus::kCompleted},
                        {"p1", "2024-05-15T09:30:00+02:00", 1, SessionStatus::kStopped}};
  for (const Plan& plan : plans) {
    SessionRecord session{plan.patient, "Shoulder abduction", plan.started, ClockKind::kVirtual,
                          "/etc/vtherapist/vtherapist.toml"};
    auto id = store->BeginSession(session);
    if (!id) return id.error();
    ExerciseRecord exercise;
    exercise.session_id = *id;
    exercise.name = "Shoulder abduction (right)";
    exercise.demonstration = ShippedDemonstration();
    exercise.prescription = {0.9, 2.0, 3.0, 1.0, 3};
    exercise.target_rom_deg = 88.0;
    auto ex = store->BeginExercise(exercise);
    if (!ex) return ex.error();
    for (int i = 0; i < plan.reps; ++i) {
      const bool p2 = std::string(plan.patient) == "p2";
      RepetitionRecord r =
          MakeRepetition(*ex, i, 0.9 - 0.05 * i, p2 ? std::nan("") : 60 + 10 * i, !p2 && i == 1);
      if (auto added = store->AddRepetition(r); !added) return added.error();
    }
    if (auto added = store->AddEvent({*id, 1.0, "state", "countdown"}); !added) {
      return added.error();
    }
    if (auto ended = store->EndSession(*id, {"2024-05-01T10:00:00+02:00", plan.status, "done"});
        !ended) {
      return ended.error();
    }
  }
  return {};
}

}  // namespace vt::daemon::report::test
