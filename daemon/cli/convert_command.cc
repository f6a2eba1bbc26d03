// `vtherapist convert IN OUT`: between BVH and skeleton-stream CSV, by extension.
#include <iostream>

#include "daemon/cli/command.h"
#include "daemon/cli/exercise_input.h"

namespace vt::cli {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
};

int RunConvert(const ConvertArgs& args) {
  int status = kExitOk;
  if (auto format = motion::MotionFormatOf(args.output); !format.ok()) {
    return Fail(kExitUsage, format.error().Message());
  }
  auto input = LoadExercise(args.input, &status);
  if (!input) return status;
  // BVH frames are evenly spaced; a stream's are not where the sensor dropped frames, so a
  // CSV is written to BVH resampled, and to CSV frame for frame.
  const bool to_bvh = *motion::MotionFormatOf(args.output) == motion::MotionFormat::kBvh;
  const motion::Clip& clip = to_bvh ? input->constant_rate : input->file.document.clip;
  if (!WriteOrFail(*input, clip, args.output, "vtherapist convert " + args.input, &status)) {
    return status;
  }
  std::cerr << "vtherapist: wrote " << args.output << " (" << clip.frame_count() << " frames at "
            << clip.fps() << " fps)\n";
  return kExitOk;
}

}  // namespace

void AddConvertCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Convert between BVH and skeleton-stream CSV by extension: CSV to BVH fits a skeleton, "
      "BVH to CSV writes Kinect-named joints by forward kinematics, BVH to BVH rewrites it");
  cmd->add_option("IN", args->input, "input motion (.bvh or .csv)")->required();
  cmd->add_option("OUT", args->output, "output motion (.bvh or .csv)")->required();
  cmd->callback([args, exit_status] { *exit_status = RunConvert(*args); });
}

}  // namespace vt::cli
