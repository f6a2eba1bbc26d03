#include "daemon/report/store_reader.h"

#include <algorithm>
#include <utility>

#include "daemon/store/session_store.h"

namespace vt::daemon::report {

Result<ReportData> ReadStore(const std::string& path, const std::string& patient) {
  auto store = SessionStore::OpenReadOnly(path);
  if (!store) return store.error();
  ReportData data;
  data.db_path = path;
  data.patient_filter = patient;
  data.schema_version = store->file_schema_version();
  auto read = store->ReadConsistently([&]() -> Status {
    auto sessions = store->Sessions(patient);
    if (!sessions) return sessions.error();
    // Oldest first by their start (a unit's clock may have been set back between two).
    std::stable_sort(sessions->begin(), sessions->end(),
                     [](const StoredSession& a, const StoredSession& b) {
                       return a.record.started < b.record.started;
                     });
    for (StoredSession& stored : *sessions) {
      SessionReport session;
      session.session = std::move(stored);
      auto exercises = store->Exercises(session.session.id);
      if (!exercises) return exercises.error();
      for (Stored<ExerciseRecord>& stored_exercise : *exercises) {
        ExerciseReport exercise{stored_exercise.id, std::move(stored_exercise.record), {}, {}};
        exercise.rom_target_note = RomTargetNote(exercise, data.schema_version);
        auto repetitions = store->Repetitions(exercise.id);
        if (!repetitions) return repetitions.error();
        for (Stored<RepetitionRecord>& repetition : *repetitions) {
          exercise.repetitions.push_back({repetition.id, std::move(repetition.record)});
        }
        session.exercises.push_back(std::move(exercise));
      }
      auto events = store->Events(session.session.id);
      if (!events) return events.error();
      session.events = std::move(*events);
      data.sessions.push_back(std::move(session));
    }
    return {};
  });
  if (!read) return read.error();
  return data;
}

}  // namespace vt::daemon::report
