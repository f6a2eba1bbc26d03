// `vtherapist correct FILE --percent P -o OUT`: enforces the detected constraints (paper §3.2).
#include <iostream>

#include "daemon/cli/command.h"
#include "daemon/cli/exercise_input.h"
#include "motion/constraints.h"

namespace vt::cli {
namespace {

struct CorrectArgs {
  std::string input;
  std::string output;
  double percent = 100;
};

int RunCorrect(const CorrectArgs& args) {
  int status = kExitOk;
  if (!(args.percent >= 0 && args.percent <= 100)) {
    return Fail(kExitUsage, "--percent must be in [0, 100]");
  }
  auto input = LoadExercise(args.input, &status);
  if (!input) return status;
  const motion::Skeleton& skeleton = input->file.document.skeleton;
  auto analysis = AnalyzeOrFail(*input, input->constant_rate, args.input, &status);
  if (!analysis) return status;
  const auto constraints = motion::WholeMotionConstraints(*analysis);
  const motion::Clip corrected =
      motion::AlignConstraints(input->constant_rate, constraints, args.percent);
  if (!WriteOrFail(*input, corrected, args.output, "vtherapist correct " + args.input, &status)) {
    return status;
  }
  nlohmann::json report = nlohmann::json::array();
  for (const auto& c : constraints) {
    report.push_back(
        {{"joint", skeleton.name(c.joint)},
         {"type", c.type == motion::ConstraintType::kPoint ? "point" : "plane"},
         {"reference", skeleton.name(c.reference)},
         {"deviation_before_m", motion::MeasureConstraintDeviation(input->constant_rate, c)},
         {"deviation_after_m", motion::MeasureConstraintDeviation(corrected, c)}});
  }
  std::cout << nlohmann::json{{"output", args.output},
                              {"percent", args.percent},
                              {"constraints", report}}
                   .dump(2)
            << "\n";
  return kExitOk;
}

}  // namespace

void AddCorrectCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<CorrectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "correct", "Enforce the exercise's detected point and plane constraints at a percentage");
  cmd->add_option("FILE", args->input, "exercise motion (.bvh or .csv)")->required();
  cmd->add_option("--percent", args->percent, "correction, 0 (none) to 100 (exact)")->required();
  cmd->add_option("-o,--output", args->output, "output motion (.bvh or .csv)")->required();
  cmd->callback([args, exit_status] { *exit_status = RunCorrect(*args); });
}

}  // namespace vt::cli
