#include "motion/repetition_score.h"

#include <algorithm>
#include <cmath>

namespace vt::motion {

namespace {

double DistanceScore(double distance_m, double zero_at_m) {
  if (!(zero_at_m > 0)) return distance_m > 0 ? 0.0 : 1.0;
  return std::clamp(1.0 - distance_m / zero_at_m, 0.0, 1.0);
}

FeedbackPhrase Band(double score) {
  if (score >= 85) return FeedbackPhrase::kExcellent;
  if (score >= 70) return FeedbackPhrase::kGood;
  if (score >= 50) return FeedbackPhrase::kKeepGoing;
  return FeedbackPhrase::kTryAgain;
}

}  // namespace

void ScoreRepetition(const ComplianceSettings& settings, RepetitionMetrics* m) {
  if (!m->valid) {
    m->trajectory_score = 0;
    m->score = 0;
    m->score_band = FeedbackPhrase::kNone;
    m->score_advice = FeedbackPhrase::kNotSeen;
    m->score_text = std::string(EnglishFeedback(m->score_advice));
    return;
  }
  m->trajectory_score = DistanceScore(m->trajectory_m, settings.score_distance_m);
  const double apex_score = DistanceScore(m->apex_m, settings.score_distance_m);
  const double hold_score = std::clamp(m->hold_completion, 0.0, 1.0);
  const double penalty = kViolationPenalty * std::min(m->violations, 2);
  m->score = std::clamp(100.0 * (kTrajectoryWeight * m->trajectory_score +
                                 kApexWeight * apex_score + kHoldWeight * hold_score) -
                            penalty,
                        0.0, 100.0);
  m->score = std::round(m->score);

  FeedbackPhrase advice = FeedbackPhrase::kNone;
  for (const ConstraintResult& c : m->constraints) {
    if (c.violated) {
      advice = c.reminder_phrase;
      break;
    }
  }
  if (advice == FeedbackPhrase::kNone) {
    const double weakest = std::min({m->trajectory_score, apex_score, hold_score});
    if (weakest >= 0.8) {
      advice = FeedbackPhrase::kFollowedClosely;
    } else if (weakest == apex_score) {
      advice = FeedbackPhrase::kReachFurther;
    } else if (weakest == hold_score) {
      advice = FeedbackPhrase::kHoldPosition;
    } else {
      advice = FeedbackPhrase::kFollowPace;
    }
  }
  m->score_band = Band(m->score);
  m->score_advice = advice;
  m->score_text = std::string(EnglishFeedback(m->score_band)) + " " +
                  std::string(EnglishFeedback(advice)) + (IsReminder(advice) ? "." : "");
}

}  // namespace vt::motion
