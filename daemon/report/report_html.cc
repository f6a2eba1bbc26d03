#include "daemon/report/report_html.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "daemon/report/report_summary.h"
#include "daemon/report/svg_plot.h"
#include "daemon/report/text_escape.h"

namespace vt::daemon::report {
namespace {

// Chart sizes in CSS pixels; the page scales them to its column.
constexpr int kChartWidth = 600;
constexpr int kChartHeight = 250;

// Print and screen styles: black on white, A4 pages, each session on its own page, charts and
// table rows never split across pages.
constexpr const char* kStyle = R"css(
body { font-family: sans-serif; color: #000; background: #fff; margin: 24px; font-size: 14px; }
h1 { font-size: 24px; margin: 0 0 4px 0; }
h2 { font-size: 20px; border-bottom: 2px solid #000; padding-bottom: 2px; margin-top: 28px; }
h3 { font-size: 16px; margin: 18px 0 6px 0; }
table { border-collapse: collapse; margin: 6px 0 12px 0; }
th, td { border: 1px solid #444; padding: 3px 6px; text-align: left; vertical-align: top; }
th { background: #e8e8e8; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.meta td, .meta th { border: none; padding: 1px 10px 1px 0; background: none; }
.charts { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 12px; }
.charts svg { width: 100%; height: auto; border: 1px solid #888; }
.note { border: 2px solid #000; padding: 6px 10px; margin: 8px 0; background: #fff4d6; }
.warn { font-weight: bold; }
.small { font-size: 12px; }
ul.log { margin: 0; padding-left: 16px; }
@page { size: A4; margin: 12mm; }
@media print {
  body { margin: 0; font-size: 11px; }
  .session { break-before: page; }
  .charts svg, tr, .note { break-inside: avoid; }
  th { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
)css";

// A number with `decimals` decimals, or an em dash when not measured.
std::string Fmt(double value, int decimals) {
  if (!std::isfinite(value)) return "\xE2\x80\x94";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}
std::string Fmt(const std::optional<double>& value, int decimals) {
  return value ? Fmt(*value, decimals) : Fmt(std::nan(""), decimals);
}

std::string Row(const std::string& head, const std::string& value) {
  return "<tr><th>" + EscapeXml(head) + "</th><td>" + value + "</td></tr>";
}

std::string Cell(const std::string& text, bool number = false) {
  return std::string(number ? "<td class=\"num\">" : "<td>") + text + "</td>";
}

std::vector<double> RepetitionNumbers(const ExerciseReport& exercise) {
  std::vector<double> x;
  for (const RepetitionReport& rep : exercise.repetitions) x.push_back(rep.record.index + 1);
  return x;
}

std::string ParameterChart(const ExerciseReport& exercise, const std::string& title,
                           const std::string& unit, double prescribed,
                           double RepetitionParameters::*field) {
  LineChart chart;
  chart.title = title + " per repetition";
  chart.x_label = "repetition";
  chart.y_label = unit;
  PlotSeries played{"played (adapted)", RepetitionNumbers(exercise), {}, kSeriesColors[0]};
  for (const RepetitionReport& rep : exercise.repetitions) {
    played.y.push_back(rep.record.parameters.*field);
  }
  chart.series.push_back(std::move(played));
  chart.references.push_back({"prescribed " + Fmt(prescribed, 2), prescribed});
  chart.y_min = 0;
  return LineChartSvg(chart, kChartWidth, kChartHeight);
}

std::string ExerciseCharts(const ExerciseReport& exercise) {
  const motion::Prescription& p = exercise.record.prescription;
  const std::vector<double> x = RepetitionNumbers(exercise);
  std::string out = "<div class=\"charts\">";

  LineChart score;
  score.title = "Score per repetition";
  score.x_label = "repetition";
  score.y_label = "score (0-100)";
  PlotSeries scores{"score", x, {}, kSeriesColors[0]};
  for (const RepetitionReport& rep : exercise.repetitions)
    scores.y.push_back(rep.record.metrics.score);
  score.series.push_back(std::move(scores));
  score.y_min = 0;
  score.y_max = 100;
  out += LineChartSvg(score, kChartWidth, kChartHeight);

  LineChart rom;
  rom.title = "Range of motion per repetition";
  rom.x_label = "repetition";
  rom.y_label = "shoulder elevation (deg)";
  PlotSeries patient{"patient's peak", x, {}, kSeriesColors[1]};
  PlotSeries therapist{"therapist at played amplitude", x, {}, kSeriesColors[0]};
  bool any_played = false;
  for (const RepetitionReport& rep : exercise.repetitions) {
    patient.y.push_back(rep.record.metrics.rom_elevation_deg);
    therapist.y.push_back(rep.record.metrics.target_rom_deg);
    any_played = any_played || KnownDeg(rep.record.metrics.target_rom_deg).has_value();
  }
  // The patient's line last, so it is drawn on top where the two meet.
  if (any_played) rom.series.push_back(std::move(therapist));
  rom.series.push_back(std::move(patient));
  if (const auto target = KnownDeg(exercise.record.target_rom_deg)) {
    rom.references.push_back({"target " + Fmt(*target, 0) + " deg (prescribed)", *target});
  }
  rom.y_min = 0;
  out += LineChartSvg(rom, kChartWidth, kChartHeight);

  out += ParameterChart(exercise, "Amplitude", "fraction of the demonstration", p.amplitude,
                        &RepetitionParameters::amplitude);
  out += ParameterChart(exercise, "Hold", "seconds", p.hold_s, &RepetitionParameters::hold_s);
  out += ParameterChart(exercise, "Speed", "times the demonstration's", p.speed,
                        &RepetitionParameters::speed);
  out += ParameterChart(exercise, "Wait", "seconds", p.wait_s, &RepetitionParameters::wait_s);
  return out + "</div>";
}

std::string RepetitionTable(const ExerciseReport& exercise) {
  std::string out =
      "<table class=\"small\"><tr><th>#</th><th>start (s)</th><th>amplitude</th><th>hold (s)</th>"
      "<th>speed</th><th>wait (s)</th><th>score</th><th>shown</th><th>ROM (deg)</th>"
      "<th>target (deg)</th><th>plane</th><th>hold held</th><th>constraint warnings</th>"
      "<th>adaptation for the next repetition</th></tr>";
  for (const RepetitionReport& rep : exercise.repetitions) {
    const RepetitionRecord& r = rep.record;
    std::string warnings;
    for (const ConstraintCheckRecord& w : r.metrics.checks) {
      if (!w.violated) continue;
      warnings += "<li class=\"warn\">" + EscapeXml(w.reminder.empty() ? w.joint : w.reminder) +
                  "</li><li class=\"small\">" + EscapeXml(w.joint) + " " + EscapeXml(w.type) +
                  " vs " + EscapeXml(w.reference) + ": " + Fmt(w.max_deviation_m * 100, 1) +
                  " cm, " + Fmt(w.violated_s, 1) + " s</li>";
    }
    std::string log;
    for (const std::string& line : AdaptationLines(r)) {
      if (!line.empty()) log += "<li>" + EscapeXml(line) + "</li>";
    }
    out += "<tr>" + Cell(std::to_string(r.index + 1), true) + Cell(Fmt(r.start_s, 1), true) +
           Cell(Fmt(r.parameters.amplitude, 2), true) + Cell(Fmt(r.parameters.hold_s, 2), true) +
           Cell(Fmt(r.parameters.speed, 2), true) + Cell(Fmt(r.parameters.wait_s, 2), true) +
           Cell(Fmt(r.metrics.score, 0), true) + Cell(EscapeXml(r.metrics.score_text)) +
           Cell(Fmt(r.metrics.rom_elevation_deg, 0), true) +
           Cell(Fmt(KnownDeg(r.metrics.target_rom_deg), 0), true) +
           Cell(EscapeXml(r.metrics.rom_plane)) +
           Cell(Fmt(r.metrics.hold_completion * 100, 0) + " %", true) +
           Cell(warnings.empty() ? "none" : "<ul class=\"log\">" + warnings + "</ul>") +
           Cell(log.empty() ? "no change" : "<ul class=\"log\">" + log + "</ul>") + "</tr>";
  }
  return out + "</table>";
}

std::string ExerciseSection(const ExerciseReport& exercise) {
  const ExerciseSummary s = SummarizeExercise(exercise);
  const motion::Prescription& p = exercise.record.prescription;
  std::string out = "<h3>Exercise " + std::to_string(exercise.record.index + 1) + ": " +
                    EscapeXml(exercise.record.name) + "</h3>";
  out += "<table>";
  out += Row("Repetitions",
             std::to_string(s.done) + " done of " + std::to_string(s.prescribed) + " prescribed");
  out += Row("Prescribed", "amplitude " + Fmt(p.amplitude, 2) + ", hold " + Fmt(p.hold_s, 1) +
                               " s, speed " + Fmt(p.speed, 2) + ", wait " + Fmt(p.wait_s, 1) +
                               " s; " + std::to_string(p.repetitions) + " repetitions x " +
                               std::to_string(exercise.record.sets) + " set(s)");
  out += Row("Mean score", Fmt(s.mean_score, 0));
  out += Row("Range of motion", "mean " + Fmt(s.mean_rom_deg, 0) + " deg, best " +
                                    Fmt(s.best_rom_deg, 0) + " deg; target " +
                                    (KnownDeg(exercise.record.target_rom_deg)
                                         ? Fmt(exercise.record.target_rom_deg, 0) + " deg"
                                         : std::string("unavailable")));
  out += Row("Constraint warnings", std::to_string(s.warnings));
  out += Row("Demonstration",
             "<span class=\"small\">" + EscapeXml(exercise.record.demonstration) + "</span>");
  out += "</table>";
  if (!KnownDeg(exercise.record.target_rom_deg)) {
    out += "<p class=\"note\">The range-of-motion target is not shown: " +
           EscapeXml(exercise.rom_target_note) + "</p>";
  }
  if (exercise.repetitions.empty()) return out + "<p>No repetition was completed.</p>";
  out += ExerciseCharts(exercise);
  out += RepetitionTable(exercise);
  return out;
}

std::string SessionSection(const SessionReport& session, size_t number, size_t count) {
  const SessionSummary s = SummarizeSession(session);
  const StoredSession& stored = session.session;
  std::string out = "<section class=\"session\"><h2>Session " + std::to_string(number) + " of " +
                    std::to_string(count) + ": " + EscapeXml(stored.record.started) + "</h2>";
  out += "<table>";
  out += Row("Patient", EscapeXml(stored.record.patient_id));
  if (!session.unit.empty()) {
    out += Row("Unit", EscapeXml(session.unit) + " at site " + EscapeXml(session.site));
  }
  out += Row("Program", EscapeXml(stored.record.program));
  out += Row("Started", EscapeXml(stored.record.started));
  out += Row("Ended", stored.end ? EscapeXml(stored.end->ended) : "not ended");
  out += Row("Status", "<b>" + EscapeXml(s.status) + "</b>");
  if (stored.end && !stored.end->summary.empty()) {
    out += Row("Summary", EscapeXml(stored.end->summary));
  }
  out += Row("Repetitions",
             std::to_string(s.done) + " done of " + std::to_string(s.prescribed) + " prescribed");
  out += Row("Mean score", Fmt(s.mean_score, 0));
  out += Row("Constraint warnings", std::to_string(s.warnings));
  out += Row("Exercise time", Fmt(s.exercise_time_s, 0) + " s (" +
                                  std::string(ClockKindName(stored.record.clock)) + " clock)");
  out += Row("Session id", std::to_string(stored.id));
  out += "</table>";
  for (const ExerciseReport& exercise : session.exercises) out += ExerciseSection(exercise);
  if (session.exercises.empty()) out += "<p>No exercise was started.</p>";
  if (!session.events.empty()) {
    out +=
        "<h3>Events</h3><table class=\"small\"><tr><th>time (s)</th><th>kind</th>"
        "<th>detail</th></tr>";
    for (const auto& event : session.events) {
      out += "<tr>" + Cell(Fmt(event.record.time_s, 1), true) + Cell(EscapeXml(event.record.kind)) +
             Cell(EscapeXml(event.record.detail)) + "</tr>";
    }
    out += "</table>";
  }
  return out + "</section>";
}

std::string Overview(const ReportData& data) {
  const OverallSummary o = SummarizeOverall(data.sessions);
  std::string out = "<section class=\"overview\"><h2>Over all sessions</h2><table>";
  out += Row("Sessions",
             std::to_string(o.sessions) + " (" + std::to_string(o.completed) + " completed)");
  out += Row("Repetitions",
             std::to_string(o.done) + " done of " + std::to_string(o.prescribed) + " prescribed");
  out += Row("Mean score", Fmt(o.mean_score, 0));
  out += Row("Adherence", o.sessions_per_week
                              ? Fmt(*o.sessions_per_week, 1) + " sessions per week over " +
                                    std::to_string(o.weeks.size()) + " ISO week(s)"
                              : std::string("unknown (no dated session)"));
  out += Row("Score trend", o.score_trend_per_session
                                ? Fmt(*o.score_trend_per_session, 1) + " points per session"
                                : std::string("needs two scored sessions"));
  out += Row("Constraint warnings", std::to_string(o.warnings));
  out += "</table><div class=\"charts\">";

  BarChart weeks;
  weeks.title = "Sessions per week";
  weeks.x_label = "ISO week";
  weeks.y_label = "sessions";
  for (const WeekCount& w : o.weeks) {
    weeks.categories.push_back(IsoWeekName(w.week));
    weeks.values.push_back(w.sessions);
  }
  out += BarChartSvg(weeks, kChartWidth, kChartHeight);

  LineChart scores;
  scores.title = "Mean score per session";
  scores.x_label = "session";
  scores.y_label = "score (0-100)";
  PlotSeries mean{"mean score", {}, {}, kSeriesColors[0]};
  for (size_t i = 0; i < data.sessions.size(); ++i) {
    mean.x.push_back(static_cast<double>(i + 1));
    mean.y.push_back(SummarizeSession(data.sessions[i]).mean_score.value_or(std::nan("")));
  }
  scores.series.push_back(std::move(mean));
  scores.y_min = 0;
  scores.y_max = 100;
  out += LineChartSvg(scores, kChartWidth, kChartHeight);
  out += "</div>";

  out +=
      "<table class=\"small\"><tr><th>session</th><th>started</th><th>week</th>"
      "<th>program</th><th>status</th><th>repetitions</th><th>mean score</th>"
      "<th>warnings</th></tr>";
  for (size_t i = 0; i < data.sessions.size(); ++i) {
    const SessionReport& session = data.sessions[i];
    const SessionSummary s = SummarizeSession(session);
    const auto week = IsoWeekOf(session.session.record.started);
    out += "<tr>" + Cell(std::to_string(i + 1), true) +
           Cell(EscapeXml(session.session.record.started)) +
           Cell(week ? IsoWeekName(*week) : "\xE2\x80\x94") +
           Cell(EscapeXml(session.session.record.program)) + Cell(EscapeXml(s.status)) +
           Cell(std::to_string(s.done) + " / " + std::to_string(s.prescribed), true) +
           Cell(Fmt(s.mean_score, 0), true) + Cell(std::to_string(s.warnings), true) + "</tr>";
  }
  return out + "</table></section>";
}

}  // namespace

std::string ReportHtml(const ReportData& data, const std::string& generated) {
  const std::string who =
      data.patient_filter.empty() ? std::string("all patients") : "patient " + data.patient_filter;
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
      "<title>Therapy report: " +
      EscapeXml(who) + "</title><style>" + kStyle + "</style></head><body>";
  out += "<header><h1>Therapy report: " + EscapeXml(who) + "</h1><table class=\"meta\">";
  out += Row("Database", EscapeXml(data.db_path));
  out += Row("Generated", EscapeXml(generated));
  out += Row("Made by",
             "vtherapist report (schema version " + std::to_string(data.schema_version) + ")");
  out += "</table></header>";
  if (data.sessions.empty()) {
    return out + "<p class=\"note\">No session is stored for " + EscapeXml(who) +
           ".</p></body></html>\n";
  }
  out += Overview(data);
  for (size_t i = 0; i < data.sessions.size(); ++i) {
    out += SessionSection(data.sessions[i], i + 1, data.sessions.size());
  }
  return out + "</body></html>\n";
}

}  // namespace vt::daemon::report
