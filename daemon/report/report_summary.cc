#include "daemon/report/report_summary.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

namespace vt::daemon::report {
namespace {

using std::chrono::days;
using std::chrono::sys_days;
using std::chrono::year_month_day;

// The Monday of ISO week 1 of ISO year `year`: the week holding 4 January.
sys_days IsoYearStart(int year) {
  const sys_days jan4 =
      year_month_day{std::chrono::year{year}, std::chrono::January, std::chrono::day{4}};
  const unsigned iso_weekday = std::chrono::weekday{jan4}.iso_encoding();  // Monday 1 .. Sunday 7
  return jan4 - days{iso_weekday - 1};
}

IsoWeek IsoWeekOfDay(sys_days day) {
  const int calendar_year = static_cast<int>(year_month_day{day}.year());
  int year = calendar_year + 1;
  while (day < IsoYearStart(year)) --year;
  const auto offset = (day - IsoYearStart(year)).count();
  return IsoWeek{year, static_cast<int>(offset / 7) + 1};
}

struct Accumulator {
  double sum = 0;
  int count = 0;
  void Add(double value) {
    if (std::isnan(value)) return;
    sum += value;
    ++count;
  }
  std::optional<double> Mean() const {
    if (count == 0) return std::nullopt;
    return sum / count;
  }
};

int Warnings(const RepetitionReport& rep) {
  const auto& checks = rep.record.metrics.checks;
  return static_cast<int>(std::count_if(checks.begin(), checks.end(),
                                        [](const ConstraintCheckRecord& w) { return w.violated; }));
}

}  // namespace

std::string IsoWeekName(const IsoWeek& week) {
  char text[16];
  std::snprintf(text, sizeof text, "%04d-W%02d", week.year, week.week);
  return text;
}

std::optional<IsoWeek> IsoWeekOf(const std::string& timestamp) {
  int y = 0;
  unsigned m = 0, d = 0;
  char tail = 0;
  if (timestamp.size() < 10 || timestamp[4] != '-' || timestamp[7] != '-') return std::nullopt;
  if (std::sscanf(timestamp.c_str(), "%4d-%2u-%2u%c", &y, &m, &d, &tail) < 3) return std::nullopt;
  const year_month_day date{std::chrono::year{y}, std::chrono::month{m}, std::chrono::day{d}};
  if (!date.ok()) return std::nullopt;
  return IsoWeekOfDay(sys_days{date});
}

IsoWeek NextIsoWeek(const IsoWeek& week) {
  return IsoWeekOfDay(IsoYearStart(week.year) + days{7 * week.week});
}

ExerciseSummary SummarizeExercise(const ExerciseReport& exercise) {
  ExerciseSummary out;
  out.done = static_cast<int>(exercise.repetitions.size());
  out.prescribed = exercise.record.prescription.repetitions * exercise.record.sets;
  Accumulator score, rom;
  for (const RepetitionReport& rep : exercise.repetitions) {
    score.Add(rep.record.metrics.score);
    const double elevation = rep.record.metrics.rom_elevation_deg;
    rom.Add(elevation);
    if (!std::isnan(elevation))
      out.best_rom_deg = std::max(out.best_rom_deg.value_or(elevation), elevation);
    out.warnings += Warnings(rep);
  }
  out.mean_score = score.Mean();
  out.mean_rom_deg = rom.Mean();
  return out;
}

SessionSummary SummarizeSession(const SessionReport& session) {
  SessionSummary out;
  Accumulator score;
  bool any = false;
  double first_s = 0, last_s = 0;
  for (const ExerciseReport& exercise : session.exercises) {
    out.prescribed += exercise.record.prescription.repetitions * exercise.record.sets;
    out.done += static_cast<int>(exercise.repetitions.size());
    for (const RepetitionReport& rep : exercise.repetitions) {
      score.Add(rep.record.metrics.score);
      out.warnings += Warnings(rep);
      first_s = any ? std::min(first_s, rep.record.start_s) : rep.record.start_s;
      last_s = any ? std::max(last_s, rep.record.end_s) : rep.record.end_s;
      any = true;
    }
  }
  out.mean_score = score.Mean();
  out.exercise_time_s = any ? last_s - first_s : 0;
  out.status = session.session.end ? std::string(SessionStatusName(session.session.end->status))
                                   : "in progress";
  return out;
}

OverallSummary SummarizeOverall(const std::vector<SessionReport>& sessions) {
  OverallSummary out;
  Accumulator score;
  std::map<IsoWeek, WeekCount> by_week;
  std::vector<double> session_scores;
  for (const SessionReport& session : sessions) {
    const SessionSummary s = SummarizeSession(session);
    ++out.sessions;
    const bool completed = s.status == "completed";
    out.completed += completed ? 1 : 0;
    out.done += s.done;
    out.prescribed += s.prescribed;
    out.warnings += s.warnings;
    for (const ExerciseReport& exercise : session.exercises) {
      for (const RepetitionReport& rep : exercise.repetitions) score.Add(rep.record.metrics.score);
    }
    if (s.mean_score) session_scores.push_back(*s.mean_score);
    if (auto week = IsoWeekOf(session.session.record.started)) {
      WeekCount& count = by_week[*week];
      count.week = *week;
      ++count.sessions;
      count.completed += completed ? 1 : 0;
    }
  }
  out.mean_score = score.Mean();
  if (!by_week.empty()) {
    const IsoWeek last = by_week.rbegin()->first;
    for (IsoWeek week = by_week.begin()->first; week <= last; week = NextIsoWeek(week)) {
      auto found = by_week.find(week);
      out.weeks.push_back(found != by_week.end() ? found->second : WeekCount{week, 0, 0});
    }
    int dated = 0;
    for (const WeekCount& week : out.weeks) dated += week.sessions;
    out.sessions_per_week = static_cast<double>(dated) / static_cast<double>(out.weeks.size());
  }
  if (session_scores.size() >= 2) {
    const double n = static_cast<double>(session_scores.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < session_scores.size(); ++i) {
      const double x = static_cast<double>(i);
      sx += x;
      sy += session_scores[i];
      sxx += x * x;
      sxy += x * session_scores[i];
    }
    out.score_trend_per_session = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  return out;
}

}  // namespace vt::daemon::report
