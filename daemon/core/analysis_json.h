// An exercise's analysis (paper §3-4) as the JSON object of `vtherapist analyze` (DESIGN.md):
// printed by the command line and saved beside a library entry made by demonstration.
#pragma once

#include <nlohmann/json.hpp>

#include "motion/exercise_analysis.h"
#include "motion/skeleton.h"

namespace vt::daemon {

nlohmann::json AnalysisJson(const motion::Skeleton& skeleton,
                            const motion::ExerciseAnalysis& analysis);

}  // namespace vt::daemon
