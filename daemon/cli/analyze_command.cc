// `vtherapist analyze FILE --json`: the exercise's structure (paper §3-4) as JSON.
#include <iostream>

#include "daemon/cli/command.h"
#include "daemon/cli/exercise_input.h"

namespace vt::cli {
namespace {

struct AnalyzeArgs {
  std::string input;
  bool json = false;
};

int RunAnalyze(const AnalyzeArgs& args) {
  int status = kExitOk;
  auto input = LoadExercise(args.input, &status);
  if (!input) return status;
  // The file's own frames, so that the JSON's frame indices are the file's.
  auto analysis = AnalyzeOrFail(*input, input->file.document.clip, args.input, &status);
  if (!analysis) return status;
  nlohmann::json out = AnalysisJson(input->file.document.skeleton, *analysis);
  out["file"] = args.input;
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << args.input << ": " << out["frames"] << " frames, arm " << out["arm"]
              << (analysis->parameterizable ? ", apex " + out["apex"].dump()
                                            : ", not parameterizable: " + analysis->reason)
              << ", " << analysis->constraints.size() << " constraints\n";
  }
  return kExitOk;
}

}  // namespace

void AddAnalyzeCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Detect the moving arm, apices, phases, amplitude and constraints of an exercise");
  cmd->add_option("FILE", args->input, "exercise motion (.bvh or .csv)")->required();
  cmd->add_flag("--json", args->json, "print the analysis as JSON on standard output");
  cmd->callback([args, exit_status] { *exit_status = RunAnalyze(*args); });
}

}  // namespace vt::cli
