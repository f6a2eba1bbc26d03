// Loading the exercise a subcommand works on, with the command line's error conventions.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "daemon/core/analysis_json.h"
#include "motion/exercise.h"
#include "motion/exercise_analysis.h"
#include "motion/motion_file.h"

namespace vt::cli {

struct ExerciseInput {
  motion::MotionFile file;
  // The motion at a constant frame rate: the file's own clip for BVH; for a CSV, the fitted
  // clip resampled at the stream's nominal rate (the sensor drops frames).
  motion::Clip constant_rate;
};

// Reads FILE (.bvh or .csv). On failure prints the reason and stores the exit status (66 when
// the file is missing, 65 when it is malformed, 64 for an unknown extension).
std::optional<ExerciseInput> LoadExercise(const std::string& path, int* exit_status);

// LoadExercise and AnalyzeOrFail in one: the exercise ready for playback and compliance.
std::optional<motion::Exercise> LoadAnalysedExercise(const std::string& path, int* exit_status);

// Analyses `clip` of `input`; on failure prints the reason (naming the file) and stores 65.
std::optional<motion::ExerciseAnalysis> AnalyzeOrFail(const ExerciseInput& input,
                                                      const motion::Clip& clip,
                                                      const std::string& path, int* exit_status);

using daemon::AnalysisJson;

// Writes `clip` of `input`'s skeleton to `path` (format by extension); on failure prints the
// reason and stores 73.
bool WriteOrFail(const ExerciseInput& input, const motion::Clip& clip, const std::string& path,
                 const std::string& source, int* exit_status);

}  // namespace vt::cli
