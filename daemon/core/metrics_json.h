// Repetition metrics and parameters as JSON: what `vtherapist score` and `simulate` print
// (DESIGN.md) and what the session store keeps of the constraint checks.
#pragma once

#include <nlohmann/json.hpp>

#include "motion/adaptation.h"
#include "motion/compliance.h"
#include "motion/parameterized_player.h"

namespace vt::daemon {

// The checked constraints: [{joint, type, reference, max_deviation_m, violated_s, violated,
// reminder}].
nlohmann::json ViolationsJson(const motion::RepetitionMetrics& metrics);

// trajectory_m, apex_m, hold_m, hold_completion, reached_amplitude, violations (a list of the
// checked constraints), rom, score and score_text, tracked_fraction, valid.
nlohmann::json MetricsJson(const motion::RepetitionMetrics& metrics);

// amplitude, hold_s, wait_s, speed.
nlohmann::json ParametersJson(const motion::Prescription& p);

// The changes one adaptation made: [{parameter, from, to, reason}].
nlohmann::json ChangesJson(const motion::AdaptationStep& step);

}  // namespace vt::daemon
