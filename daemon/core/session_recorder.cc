#include "daemon/core/session_recorder.h"

#include <cstdio>

#include "daemon/core/metrics_json.h"

namespace vt::daemon {

RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = outcome.index;
  r.start_s = outcome.start_s;
  r.end_s = outcome.end_s;
  r.parameters = {outcome.parameters.amplitude, outcome.parameters.hold_s,
                  outcome.parameters.wait_s, outcome.parameters.speed};
  const motion::RepetitionMetrics& m = outcome.metrics;
  r.metrics.trajectory_m = m.trajectory_m;
  r.metrics.apex_m = m.apex_m;
  r.metrics.hold_m = m.hold_m;
  r.metrics.hold_completion = m.hold_completion;
  r.metrics.rom_elevation_deg = m.rom.elevation_deg;
  r.metrics.rom_plane_deg = m.rom.plane_deg;
  r.metrics.rom_plane = std::string(motion::ElevationPlaneName(m.rom.plane_deg));
  r.metrics.score = m.score;
  r.metrics.score_text = m.score_text;
  r.metrics.violations_json = ViolationsJson(m).dump();
  std::string log;
  for (const std::string& line : outcome.adaptation.log) log += (log.empty() ? "" : "\n") + line;
  r.adaptation_log = log;
  return r;
}

void StoreRecorder::Report(const motion::Error& error) {
  ++failed_writes_;
  std::fprintf(stderr, "vtherapistd: session store: %s\n", error.Message().c_str());
}

void StoreRecorder::SessionStarted(const SessionRecord& session) {
  auto id = store_->BeginSession(session);
  if (!id) return Report(id.error());
  session_id_ = *id;
}

void StoreRecorder::ExerciseStarted(int index, const config::ProgramExercise& exercise) {
  ExerciseRecord record;
  record.session_id = session_id_;
  record.index = index;
  record.name = exercise.entry.name;
  record.demonstration = exercise.entry.demonstration;
  record.prescription = exercise.prescription;
  record.sets = exercise.sets;
  auto id = store_->BeginExercise(record);
  if (!id) return Report(id.error());
  exercise_id_ = *id;
}

void StoreRecorder::RepetitionDone(const RepetitionOutcome& outcome) {
  if (auto id = store_->AddRepetition(ToRecord(outcome, exercise_id_)); !id) Report(id.error());
}

void StoreRecorder::Event(double time_s, std::string_view kind, std::string_view detail) {
  if (session_id_ == 0) return;  // events outside a session go to the log only
  EventRecord record{session_id_, time_s, std::string(kind), std::string(detail)};
  if (auto id = store_->AddEvent(record); !id) Report(id.error());
}

void StoreRecorder::SessionEnded(const SessionEnd& end) {
  if (session_id_ == 0) return;
  if (auto ok = store_->EndSession(session_id_, end); !ok) Report(ok.error());
  session_id_ = exercise_id_ = 0;
}

}  // namespace vt::daemon
