// Scoring a recorded repetition against an exercise offline (`vtherapist score`): the same
// metrics as the live loop (motion/compliance.h), with the recording aligned to the
// demonstration phase by phase instead of by the clock, since nobody was following a playback.
#pragma once

#include "base/result.h"
#include "motion/compliance.h"
#include "motion/compliance_settings.h"
#include "motion/exercise.h"

namespace vt::motion {

// How the performance's time was mapped onto the demonstration's.
enum class PerformanceAlignment {
  kPhases,   // init, hold and return of both found (§4): each phase stretched onto its match
  kUniform,  // the performance's apices were not found: its duration stretched uniformly
};

struct PerformanceScore {
  RepetitionMetrics metrics;
  PerformanceAlignment alignment = PerformanceAlignment::kPhases;
};

// Scores `performance` (one repetition; a skeleton stream is used as tracked, a BVH through its
// joints' positions) against `exercise`, which must be parameterizable. Every performance frame
// is compared with the demonstration at the aligned time; the reaction window is not used
// (settings.reaction_time_s is taken as 0). Errors when the exercise cannot be parameterized or
// the performance lacks the joints compared.
Result<PerformanceScore> ScorePerformance(const Exercise& exercise, const Exercise& performance,
                                          const ComplianceSettings& settings = {});

}  // namespace vt::motion
