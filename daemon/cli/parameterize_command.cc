// `vtherapist parameterize FILE --amplitude A --hold H --wait W --speed S [--reps N] -o OUT`.
#include <iostream>

#include "daemon/cli/command.h"
#include "daemon/cli/exercise_input.h"
#include "motion/parameterized_player.h"

namespace vt::cli {
namespace {

struct ParameterizeArgs {
  std::string input;
  std::string output;
  motion::Prescription prescription;
};

int RunParameterize(const ParameterizeArgs& args) {
  int status = kExitOk;
  if (auto valid = motion::ValidatePrescription(args.prescription); !valid.ok()) {
    return Fail(kExitUsage, valid.error().reason);
  }
  auto input = LoadExercise(args.input, &status);
  if (!input) return status;
  const motion::Skeleton& skeleton = input->file.document.skeleton;
  auto analysis = AnalyzeOrFail(*input, input->constant_rate, args.input, &status);
  if (!analysis) return status;
  auto player = motion::ParameterizedPlayer::Prepare(skeleton, input->constant_rate, *analysis,
                                                     args.prescription);
  if (!player.ok()) return Fail(kExitDataErr, args.input + ": " + player.error().reason);
  const motion::Clip out =
      motion::RenderPlayback(*player, skeleton.joint_count(), input->constant_rate.fps());
  if (!WriteOrFail(*input, out, args.output, "vtherapist parameterize " + args.input, &status)) {
    return status;
  }
  const motion::Prescription& p = args.prescription;
  nlohmann::json summary = {{"output", args.output},
                            {"frames", out.frame_count()},
                            {"fps", out.fps()},
                            {"duration_s", player->duration()},
                            {"amplitude", p.amplitude},
                            {"hold_s", p.hold_s},
                            {"wait_s", p.wait_s},
                            {"speed", p.speed},
                            {"repetitions", p.repetitions},
                            {"init_s", player->init_duration()},
                            {"return_s", player->return_duration()}};
  std::cout << summary.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void AddParameterizeCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<ParameterizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "parameterize",
      "Write the exercise played with a prescription (amplitude, hold, wait, speed)");
  cmd->add_option("FILE", args->input, "exercise motion (.bvh or .csv)")->required();
  cmd->add_option("--amplitude", args->prescription.amplitude,
                  "fraction of the demonstrated amplitude, in (0, 1]")
      ->required();
  cmd->add_option("--hold", args->prescription.hold_s, "seconds held at the top")->required();
  cmd->add_option("--wait", args->prescription.wait_s, "seconds at rest between repetitions")
      ->required();
  cmd->add_option("--speed", args->prescription.speed, "speed multiplier (2 = twice as fast)")
      ->required();
  cmd->add_option("--reps", args->prescription.repetitions, "repetitions (default 1)");
  cmd->add_option("-o,--output", args->output, "output motion (.bvh or .csv)")->required();
  cmd->callback([args, exit_status] { *exit_status = RunParameterize(*args); });
}

}  // namespace vt::cli
