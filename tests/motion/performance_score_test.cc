// Offline scoring on real recordings (issue #4, "Must show"): with one correct UI-PRMD episode as
// the exercise, the subject's other correct episodes score higher than the incorrect ones, for
// every movement.
#include "motion/performance_score.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.h"

namespace vt::motion {
namespace {

Exercise Load(const std::string& name) {
  auto e = LoadExercise(test::SharedData(name));
  EXPECT_TRUE(e.ok()) << (e.ok() ? "" : e.error().Message());
  return std::move(*e);
}

double Score(const Exercise& exercise, const std::string& name) {
  auto scored = ScorePerformance(exercise, Load(name));
  EXPECT_TRUE(scored.ok()) << (scored.ok() ? "" : scored.error().Message());
  return scored.ok() ? scored->metrics.score : -1;
}

TEST(ScorePerformance, CorrectEpisodesOfUiPrmdOutscoreIncorrectOnesForEveryMovement) {
  for (const char* movement : {"m07", "m08", "m09", "m10"}) {
    const std::string prefix = std::string("uiprmd_") + movement + "_s01_";
    const Exercise exercise = Load(prefix + "e01_correct.csv");
    double worst_correct = 100, best_incorrect = 0;
    for (const char* episode : {"e02", "e03"}) {
      worst_correct = std::min(worst_correct, Score(exercise, prefix + episode + "_correct.csv"));
    }
    for (const char* episode : {"e01", "e02", "e03"}) {
      best_incorrect =
          std::max(best_incorrect, Score(exercise, prefix + episode + "_incorrect.csv"));
    }
    std::printf("  %s: worst other correct %.0f, best incorrect %.0f\n", movement, worst_correct,
                best_incorrect);
    EXPECT_GT(worst_correct, best_incorrect) << movement;
  }
}

TEST(ScorePerformance, AnExerciseScoredAgainstItselfIsPerfect) {
  const Exercise exercise = Load("uiprmd_m07_s01_e01_correct.csv");
  auto scored = ScorePerformance(exercise, exercise);
  ASSERT_TRUE(scored.ok());
  EXPECT_EQ(scored->alignment, PerformanceAlignment::kPhases);
  // The demonstration is the fitted clip, the performance the raw stream: what is left is the
  // fit's error and Kinect's frame-to-frame bone lengths against the steadied arm length.
  EXPECT_LT(scored->metrics.trajectory_m, 0.03);
  EXPECT_GE(scored->metrics.score, 90);
}

TEST(ScorePerformance, RefusesAnExerciseThatCannotBeParameterized) {
  Exercise exercise = Load("uiprmd_m07_s01_e01_correct.csv");
  exercise.analysis.parameterizable = false;
  exercise.analysis.reason = "no apex";
  EXPECT_FALSE(ScorePerformance(exercise, exercise).ok());
}

}  // namespace
}  // namespace vt::motion
