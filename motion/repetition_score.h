// The overall score of one repetition, 0-100, with a short text for the patient (paper §5:
// "an overall performance score with explanatory text").
#pragma once

#include "motion/compliance.h"
#include "motion/compliance_settings.h"

namespace vt::motion {

// Weights of the score's parts: following the movement, reaching the apex, keeping the hold.
inline constexpr double kTrajectoryWeight = 0.4;
inline constexpr double kApexWeight = 0.35;
inline constexpr double kHoldWeight = 0.25;
// Points taken off per violated constraint, at most twice.
inline constexpr double kViolationPenalty = 15.0;

// Fills metrics->trajectory_score, score and score_text from the other fields. Each distance
// scores 1 - d / score_distance_m (clamped to [0, 1]); the hold scores its completion; the
// weighted sum is scaled to 100, less the violation penalty. The text names the score's band and
// the weakest part: a violated constraint's reminder first, then the apex, the hold or the
// trajectory. An invalid repetition scores 0 with "You were not seen: step into view".
void ScoreRepetition(const ComplianceSettings& settings, RepetitionMetrics* metrics);

}  // namespace vt::motion
