#include "daemon/report/report_json.h"

#include <cmath>
#include <optional>

#include "daemon/report/report_summary.h"

namespace vt::daemon::report {
namespace {

using nlohmann::json;

json Number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }
json Number(const std::optional<double>& value) { return value ? Number(*value) : json(nullptr); }

json CheckJson(const ConstraintCheckRecord& w) {
  return {{"joint", w.joint},
          {"type", w.type},
          {"reference", w.reference},
          {"max_deviation_m", Number(w.max_deviation_m)},
          {"violated_s", Number(w.violated_s)},
          {"violated", w.violated},
          {"reminder", w.reminder}};
}

json RepetitionJson(const RepetitionReport& rep) {
  const RepetitionRecord& r = rep.record;
  const RepetitionMetrics& m = r.metrics;
  json warnings = json::array(), checks = json::array(), adaptation = json::array();
  for (const ConstraintCheckRecord& w : m.checks) {
    checks.push_back(CheckJson(w));
    if (w.violated) warnings.push_back(CheckJson(w));
  }
  for (const std::string& line : AdaptationLines(r)) {
    if (!line.empty()) adaptation.push_back(line);
  }
  return {{"id", rep.id},
          {"index", r.index},
          {"start_s", Number(r.start_s)},
          {"end_s", Number(r.end_s)},
          {"parameters",
           {{"amplitude", Number(r.parameters.amplitude)},
            {"hold_s", Number(r.parameters.hold_s)},
            {"wait_s", Number(r.parameters.wait_s)},
            {"speed", Number(r.parameters.speed)}}},
          {"metrics",
           {{"trajectory_m", Number(m.trajectory_m)},
            {"apex_m", Number(m.apex_m)},
            {"hold_m", Number(m.hold_m)},
            {"hold_completion", Number(m.hold_completion)},
            {"rom_elevation_deg", Number(m.rom_elevation_deg)},
            {"rom_plane_deg", Number(m.rom_plane_deg)},
            {"rom_plane", m.rom_plane},
            {"score", Number(m.score)},
            {"score_text", m.score_text}}},
          {"rom_target_deg", Number(m.target_rom_deg)},
          {"warnings", warnings},
          {"checks", checks},
          {"adaptation", adaptation}};
}

json ExerciseJson(const ExerciseReport& exercise) {
  const ExerciseSummary s = SummarizeExercise(exercise);
  const motion::Prescription& p = exercise.record.prescription;
  json reps = json::array();
  for (const RepetitionReport& rep : exercise.repetitions) reps.push_back(RepetitionJson(rep));
  return {{"id", exercise.id},
          {"index", exercise.record.index},
          {"name", exercise.record.name},
          {"demonstration", exercise.record.demonstration},
          {"prescribed",
           {{"amplitude", Number(p.amplitude)},
            {"hold_s", Number(p.hold_s)},
            {"wait_s", Number(p.wait_s)},
            {"speed", Number(p.speed)},
            {"repetitions", p.repetitions},
            {"sets", exercise.record.sets}}},
          {"repetitions_done", s.done},
          {"repetitions_prescribed", s.prescribed},
          {"mean_score", Number(s.mean_score)},
          {"warnings", s.warnings},
          {"mean_rom_deg", Number(s.mean_rom_deg)},
          {"best_rom_deg", Number(s.best_rom_deg)},
          {"rom_target_deg", Number(exercise.record.target_rom_deg)},
          {"rom_target_note", exercise.rom_target_note},
          {"repetitions", reps}};
}

json SessionJson(const SessionReport& session) {
  const SessionSummary s = SummarizeSession(session);
  const StoredSession& stored = session.session;
  json exercises = json::array(), events = json::array();
  for (const ExerciseReport& exercise : session.exercises)
    exercises.push_back(ExerciseJson(exercise));
  for (const auto& event : session.events) {
    events.push_back({{"time_s", Number(event.record.time_s)},
                      {"kind", event.record.kind},
                      {"detail", event.record.detail}});
  }
  const auto week = IsoWeekOf(stored.record.started);
  return {{"id", stored.id},
          {"patient_id", stored.record.patient_id},
          {"site", session.site.empty() ? json(nullptr) : json(session.site)},
          {"unit", session.unit.empty() ? json(nullptr) : json(session.unit)},
          {"program", stored.record.program},
          {"started", stored.record.started},
          {"iso_week", week ? json(IsoWeekName(*week)) : json(nullptr)},
          {"ended", stored.end ? json(stored.end->ended) : json(nullptr)},
          {"status", s.status},
          {"summary_text", stored.end ? json(stored.end->summary) : json(nullptr)},
          {"clock", std::string(ClockKindName(stored.record.clock))},
          {"config_path", stored.record.config_path},
          {"repetitions_done", s.done},
          {"repetitions_prescribed", s.prescribed},
          {"mean_score", Number(s.mean_score)},
          {"warnings", s.warnings},
          {"exercise_time_s", Number(s.exercise_time_s)},
          {"exercises", exercises},
          {"events", events}};
}

}  // namespace

json ReportJson(const ReportData& data) {
  const OverallSummary o = SummarizeOverall(data.sessions);
  json weeks = json::array(), sessions = json::array();
  for (const WeekCount& w : o.weeks) {
    weeks.push_back(
        {{"week", IsoWeekName(w.week)}, {"sessions", w.sessions}, {"completed", w.completed}});
  }
  for (const SessionReport& session : data.sessions) sessions.push_back(SessionJson(session));
  return {{"database", data.db_path},
          {"schema_version", data.schema_version},
          {"patient", data.patient_filter.empty() ? json(nullptr) : json(data.patient_filter)},
          {"summary",
           {{"sessions", o.sessions},
            {"completed", o.completed},
            {"repetitions_done", o.done},
            {"repetitions_prescribed", o.prescribed},
            {"mean_score", Number(o.mean_score)},
            {"warnings", o.warnings},
            {"sessions_per_week", Number(o.sessions_per_week)},
            {"score_trend_per_session", Number(o.score_trend_per_session)},
            {"weeks", weeks}}},
          {"sessions", sessions}};
}

}  // namespace vt::daemon::report
