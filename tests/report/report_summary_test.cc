#include "daemon/report/report_summary.h"

#include <gtest/gtest.h>

#include <cmath>

#include "report_fixture.h"

namespace vt::daemon::report {
namespace {

SessionReport MakeSession(const std::string& started, int reps, int prescribed,
                          std::optional<SessionStatus> status) {
  SessionReport s;
  s.session.record.started = started;
  if (status) s.session.end = SessionEnd{started, *status, ""};
  ExerciseReport exercise;
  exercise.record.prescription.repetitions = prescribed;
  for (int i = 0; i < reps; ++i) {
    RepetitionReport rep;
    rep.record = test::MakeRepetition(1, i, 0.9, 50 + 10 * i, i == 0);
    rep.record.metrics.checks = {
        {"ElbowRight", "point", "ShoulderRight", 0.09, i == 0 ? 1.0 : 0.0, i == 0, "x"}};
    exercise.repetitions.push_back(rep);
  }
  s.exercises.push_back(exercise);
  return s;
}

TEST(ReportIsoWeek, FollowsTheIsoCalendarAcrossNewYear) {
  EXPECT_EQ(IsoWeekOf("2024-05-01T09:30:00+02:00"), (IsoWeek{2024, 18}));
  EXPECT_EQ(IsoWeekOf("2021-01-03T23:00:00+00:00"), (IsoWeek{2020, 53}));  // a Sunday
  EXPECT_EQ(IsoWeekOf("2021-01-04"), (IsoWeek{2021, 1}));                  // the Monday after
  EXPECT_EQ(IsoWeekOf("2024-12-30T08:00:00Z"), (IsoWeek{2025, 1}));
  EXPECT_EQ(IsoWeekOf("1970-01-01T00:00:20+00:00"), (IsoWeek{1970, 1}));  // the virtual clock
  EXPECT_EQ(IsoWeekName({2020, 3}), "2020-W03");
  EXPECT_EQ(NextIsoWeek({2020, 53}), (IsoWeek{2021, 1}));
  EXPECT_EQ(NextIsoWeek({2024, 18}), (IsoWeek{2024, 19}));
}

TEST(ReportIsoWeek, RefusesTimestampsWithoutAValidDate) {
  EXPECT_FALSE(IsoWeekOf(""));
  EXPECT_FALSE(IsoWeekOf("yesterday"));
  EXPECT_FALSE(IsoWeekOf("2024-02-30T00:00:00Z"));
  EXPECT_FALSE(IsoWeekOf("2024/05/01"));
}

TEST(ReportSummarizeExercise, CountsDoneAgainstPrescribedAndWarnings) {
  const SessionReport s = MakeSession("2024-05-01", 3, 5, SessionStatus::kStopped);
  const ExerciseSummary e = SummarizeExercise(s.exercises[0]);
  EXPECT_EQ(e.done, 3);
  EXPECT_EQ(e.prescribed, 5);
  ASSERT_TRUE(e.mean_score);
  EXPECT_DOUBLE_EQ(*e.mean_score, 60);
  EXPECT_EQ(e.warnings, 1);
  EXPECT_DOUBLE_EQ(*e.mean_rom_deg, 75);
  EXPECT_DOUBLE_EQ(*e.best_rom_deg, 80);
}

TEST(ReportSummarizeExercise, PrescribedCountsEverySet) {
  SessionReport s = MakeSession("2024-05-01", 3, 5, SessionStatus::kStopped);
  s.exercises[0].record.sets = 3;
  EXPECT_EQ(SummarizeExercise(s.exercises[0]).prescribed, 15);
  EXPECT_EQ(SummarizeSession(s).prescribed, 15);
}

TEST(ReportSummarizeSession, LeavesUnmeasuredScoresOutOfTheMean) {
  SessionReport s = MakeSession("2024-05-01", 2, 2, std::nullopt);
  s.exercises[0].repetitions[1].record.metrics.score = std::nan("");
  const SessionSummary summary = SummarizeSession(s);
  EXPECT_DOUBLE_EQ(*summary.mean_score, 50);
  EXPECT_EQ(summary.status, "in progress");
  EXPECT_DOUBLE_EQ(summary.exercise_time_s, 17.5);
  s.exercises[0].repetitions[0].record.metrics.score = std::nan("");
  EXPECT_FALSE(SummarizeSession(s).mean_score);
}

TEST(ReportSummarizeOverall, CountsSessionsPerWeekIncludingEmptyWeeks) {
  std::vector<SessionReport> sessions = {
      MakeSession("2024-05-01T09:00:00+02:00", 3, 3, SessionStatus::kCompleted),  // W18
      MakeSession("2024-05-03T09:00:00+02:00", 1, 3, SessionStatus::kStopped),    // W18
      MakeSession("2024-05-20T09:00:00+02:00", 3, 3, SessionStatus::kCompleted),  // W21
  };
  const OverallSummary o = SummarizeOverall(sessions);
  EXPECT_EQ(o.sessions, 3);
  EXPECT_EQ(o.completed, 2);
  EXPECT_EQ(o.done, 7);
  EXPECT_EQ(o.prescribed, 9);
  ASSERT_EQ(o.weeks.size(), 4u);
  EXPECT_EQ(o.weeks[0].week, (IsoWeek{2024, 18}));
  EXPECT_EQ(o.weeks[0].sessions, 2);
  EXPECT_EQ(o.weeks[0].completed, 1);
  EXPECT_EQ(o.weeks[1].sessions, 0);
  EXPECT_EQ(o.weeks[2].sessions, 0);
  EXPECT_EQ(o.weeks[3].sessions, 1);
  ASSERT_TRUE(o.sessions_per_week);
  EXPECT_DOUBLE_EQ(*o.sessions_per_week, 0.75);
  // Session means 60, 50, 60: the least-squares slope is 0.
  ASSERT_TRUE(o.score_trend_per_session);
  EXPECT_NEAR(*o.score_trend_per_session, 0, 1e-12);
}

TEST(ReportSummarizeOverall, TrendFollowsTheSessionScores) {
  std::vector<SessionReport> sessions;
  for (int i = 0; i < 3; ++i) {
    SessionReport s = MakeSession("2024-05-0" + std::to_string(i + 1), 1, 1, std::nullopt);
    s.exercises[0].repetitions[0].record.metrics.score = 40 + 10 * i;
    sessions.push_back(s);
  }
  const OverallSummary o = SummarizeOverall(sessions);
  EXPECT_NEAR(*o.score_trend_per_session, 10, 1e-9);
  EXPECT_FALSE(SummarizeOverall({sessions[0]}).score_trend_per_session);
}

TEST(ReportSummarizeOverall, NoSessionsGiveNoAdherence) {
  const OverallSummary o = SummarizeOverall({});
  EXPECT_EQ(o.sessions, 0);
  EXPECT_TRUE(o.weeks.empty());
  EXPECT_FALSE(o.sessions_per_week);
  EXPECT_FALSE(o.mean_score);
}

}  // namespace
}  // namespace vt::daemon::report
