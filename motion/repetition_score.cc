#include "motion/repetition_score.h"

#include <algorithm>
#include <cmath>

namespace vt::motion {

namespace {

double DistanceScore(double distance_m, double zero_at_m) {
  if (!(zero_at_m > 0)) return distance_m > 0 ? 0.0 : 1.0;
  return std::clamp(1.0 - distance_m / zero_at_m, 0.0, 1.0);
}

std::string Band(double score) {
  if (score >= 85) return "Excellent!";
  if (score >= 70) return "Good.";
  if (score >= 50) return "Keep going.";
  return "Let's try again.";
}

}  // namespace

void ScoreRepetition(const ComplianceSettings& settings, RepetitionMetrics* m) {
  if (!m->valid) {
    m->trajectory_score = 0;
    m->score = 0;
    m->score_text = "You were not seen: step into view";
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

  std::string advice;
  for (const ConstraintResult& c : m->constraints) {
    if (c.violated) {
      advice = c.reminder + ".";
      break;
    }
  }
  if (advice.empty()) {
    const double weakest = std::min({m->trajectory_score, apex_score, hold_score});
    if (weakest >= 0.8) {
      advice = "You followed the movement closely.";
    } else if (weakest == apex_score) {
      advice = "Try to reach a little further.";
    } else if (weakest == hold_score) {
      advice = "Hold the position until the therapist moves on.";
    } else {
      advice = "Follow the therapist's pace more closely.";
    }
  }
  m->score_text = Band(m->score) + " " + advice;
}

}  // namespace vt::motion
