// The numbers a clinician reads first (issue #8): per session and exercise, repetitions done
// against prescribed, mean score and constraint warnings; over sessions, adherence as sessions
// per ISO week and the trend of the mean score. Pure functions of the report model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "daemon/report/report_model.h"

namespace vt::daemon::report {

// A week of the ISO-8601 calendar: weeks start on Monday, week 1 holds the year's first
// Thursday.
struct IsoWeek {
  int year = 0;  // the ISO week-numbering year (may differ from the calendar year at new year)
  int week = 0;  // [1, 53]
  auto operator<=>(const IsoWeek&) const = default;
};

// "2024-W18".
std::string IsoWeekName(const IsoWeek& week);

// The ISO week of the local date in an ISO-8601 timestamp ("2024-05-01T09:30:00+02:00": the date
// the patient lived, before any offset); nullopt when it does not start with a valid YYYY-MM-DD.
std::optional<IsoWeek> IsoWeekOf(const std::string& timestamp);

// The week after `week`.
IsoWeek NextIsoWeek(const IsoWeek& week);

struct ExerciseSummary {
  int done = 0;        // repetitions stored
  int prescribed = 0;  // repetitions prescribed (per set, as stored)
  // Mean over the repetitions with a score (NaN scores are not measured); nullopt without one.
  std::optional<double> mean_score;
  int warnings = 0;  // violated constraint checks over all repetitions
  // Mean and best patient peak elevation, degrees; nullopt without a measured one.
  std::optional<double> mean_rom_deg;
  std::optional<double> best_rom_deg;
};

struct SessionSummary {
  int done = 0;
  int prescribed = 0;
  std::optional<double> mean_score;
  int warnings = 0;
  // From the first repetition's start to the last's end on the session's clock, seconds; 0
  // without repetitions.
  double exercise_time_s = 0;
  // "completed", "stopped", "interrupted", or "in progress" while it has not ended.
  std::string status;
};

// Sessions started in one ISO week.
struct WeekCount {
  IsoWeek week;
  int sessions = 0;
  int completed = 0;  // of them, how many ended "completed"
};

struct OverallSummary {
  int sessions = 0;
  int completed = 0;
  int done = 0;
  int prescribed = 0;
  std::optional<double> mean_score;
  int warnings = 0;
  // Every week from the first session's to the last's, weeks without a session included (they
  // are what adherence is about); sessions whose start has no date are not counted here.
  std::vector<WeekCount> weeks;
  // Sessions per week over `weeks`; nullopt without a dated session.
  std::optional<double> sessions_per_week;
  // Least-squares slope of the sessions' mean scores against their order, points per session;
  // nullopt with fewer than two scored sessions.
  std::optional<double> score_trend_per_session;
};

ExerciseSummary SummarizeExercise(const ExerciseReport& exercise);
SessionSummary SummarizeSession(const SessionReport& session);
OverallSummary SummarizeOverall(const std::vector<SessionReport>& sessions);

}  // namespace vt::daemon::report
