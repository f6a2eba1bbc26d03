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

namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json AnalysisJson(const motion::Skeleton& skeleton, const motion::ExerciseAnalysis& a) {
  using nlohmann::json;
  json out;
  out["frames"] = a.frames;
  out["fps"] = a.fps;
  out["duration_s"] = a.duration_s;
  out["arm"] = std::string(motion::MovingArmName(a.arm.arm));
  out["arm_extent_m"] = {{"left", a.arm.left_extent_m}, {"right", a.arm.right_extent_m}};
  out["effector"] = a.effector >= 0 ? json(skeleton.name(a.effector)) : json(nullptr);
  out["parameterizable"] = a.parameterizable;
  if (!a.parameterizable) out["reason"] = a.reason;
  out["amplitude_m"] = a.amplitude_m;
  if (a.parameterizable) {
    const int last = a.frames - 1;
    out["apex"] = {a.apex.apex1, a.apex.apex2};
    out["phases"] = {{"init", {0, a.apex.apex1}},
                     {"hold", a.apex.has_hold() ? json{a.apex.apex1, a.apex.apex2} : json(nullptr)},
                     {"return", {a.apex.apex2, last}}};
    out["init_path_m"] = a.init_path_m;
    out["return_path_m"] = a.return_path_m;
  } else {
    out["apex"] = nullptr;
    out["phases"] = nullptr;
  }
  json constraints = json::array();
  for (const auto& pc : a.constraints) {
    const motion::Constraint& c = pc.constraint;
    json item = {{"joint", skeleton.name(c.joint)},
                 {"child", skeleton.name(c.child)},
                 {"reference", skeleton.name(c.reference)},
                 {"type", c.type == motion::ConstraintType::kPoint ? "point" : "plane"},
                 {"phase", std::string(motion::ExercisePhaseName(pc.phase))},
                 {"frames", {c.first_frame, c.last_frame}},
                 {"deviation_m", c.deviation_m},
                 {"point", Vec(c.point)}};
    if (c.type == motion::ConstraintType::kPlane) item["normal"] = Vec(c.normal);
    constraints.push_back(item);
  }
  out["constraints"] = constraints;
  return out;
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
