#include "daemon/cli/exercise_input.h"

#include <filesystem>

#include "daemon/cli/command.h"
#include "motion/exercise.h"

namespace vt::cli {

std::optional<ExerciseInput> LoadExercise(const std::string& path, int* exit_status) {
  if (auto format = motion::MotionFormatOf(path); !format.ok()) {
    *exit_status = Fail(kExitUsage, format.error().Message());
    return std::nullopt;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *exit_status = Fail(kExitNoInput, path + ": no such file");
    return std::nullopt;
  }
  auto file = motion::ReadMotionFile(path);
  if (!file.ok()) {
    *exit_status = Fail(kExitDataErr, file.error().Message());
    return std::nullopt;
  }
  ExerciseInput input{std::move(file).value(), {}};
  input.constant_rate = motion::ConstantRateClip(input.file);
  return input;
}

std::optional<motion::Exercise> LoadAnalysedExercise(const std::string& path, int* exit_status) {
  auto input = LoadExercise(path, exit_status);
  if (!input) return std::nullopt;
  auto analysis = AnalyzeOrFail(*input, input->constant_rate, path, exit_status);
  if (!analysis) return std::nullopt;
  return motion::Exercise{std::move(input->file), std::move(input->constant_rate),
                          std::move(*analysis)};
}

std::optional<motion::ExerciseAnalysis> AnalyzeOrFail(const ExerciseInput& input,
                                                      const motion::Clip& clip,
                                                      const std::string& path, int* exit_status) {
  auto analysis = motion::AnalyzeExercise(input.file.document.skeleton, clip);
  if (!analysis.ok()) {
    *exit_status = Fail(kExitDataErr, path + ": " + analysis.error().reason);
    return std::nullopt;
  }
  return std::move(analysis).value();
}

bool WriteOrFail(const ExerciseInput& input, const motion::Clip& clip, const std::string& path,
                 const std::string& source, int* exit_status) {
  if (auto format = motion::MotionFormatOf(path); !format.ok()) {
    *exit_status = Fail(kExitUsage, format.error().Message());
    return false;
  }
  // The input's skeleton and BVH layout with the new clip (not a copy of the input's clip).
  const motion::BvhDocument& in = input.file.document;
  const motion::BvhDocument document{in.skeleton, clip, in.layout, in.metres_per_unit};
  auto written = motion::WriteMotionFile(path, document, source);
  if (!written.ok()) {
    *exit_status = Fail(kExitCantCreat, written.error().Message());
    return false;
  }
  return true;
}

}  // namespace vt::cli
