// `vtherapist synth-depth IN.csv -o OUT.oni`: a skeleton stream rendered as depth frames.
#include <cmath>
#include <iostream>
#include <memory>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "motion/skeleton_stream_csv.h"
#include "vision/depth_synthesis.h"
#include "vision/oni_writer.h"

namespace vt::cli {
namespace {

struct SynthDepthArgs {
  std::string input;
  std::string output;
  std::string noise = "kinect";
  std::string resolution = "320x240";
  double distance_m = 2.3;
  uint32_t seed = 1;
};

int RunSynthDepth(const SynthDepthArgs& args) {
  vision::DepthSynthesisOptions options;
  if (args.resolution == "320x240") {
    options.intrinsics.width = 320;
    options.intrinsics.height = 240;
  } else if (args.resolution == "640x480") {
    options.intrinsics.width = 640;
    options.intrinsics.height = 480;
  } else {
    return Fail(kExitUsage, "--resolution must be 320x240 or 640x480, got " + args.resolution);
  }
  if (args.noise != "kinect" && args.noise != "none") {
    return Fail(kExitUsage, "--noise must be kinect or none, got " + args.noise);
  }
  if (!(args.distance_m >= 2.0 && args.distance_m <= 2.5)) {
    return Fail(kExitUsage, "--distance must be 2.0..2.5 m");
  }
  options.add_noise = args.noise == "kinect";
  options.seed = args.seed;
  auto stream = motion::ReadSkeletonStreamCsvFile(args.input);
  if (!stream.ok()) {
    const bool missing = stream.error().reason.find("cannot open") != std::string::npos;
    return Fail(missing ? kExitNoInput : kExitDataErr, stream.error().Message());
  }
  if (stream->frame_count() == 0) return Fail(kExitDataErr, args.input + ": no frames");
  const motion::SkeletonStream placed = vision::PlaceBeforeSensor(*stream, args.distance_m);
  const auto frames = vision::SynthesizeDepth(placed, options);
  const int fps = static_cast<int>(std::lround(std::clamp(stream->NominalFps(), 1.0, 120.0)));
  auto written = vision::WriteOniFile(args.output, frames, fps);
  if (!written.ok()) return Fail(kExitCantCreat, written.error().Message());
  std::cerr << "vtherapist: wrote " << args.output << " (" << frames.size() << " depth frames, "
            << args.resolution << ", noise " << args.noise << ")\n";
  return kExitOk;
}

}  // namespace

void AddSynthDepthCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<SynthDepthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth-depth",
      "Render a skeleton stream as depth frames of a capsule body 2-2.5 m from the sensor, "
      "with Kinect-like noise, into an OpenNI2 .oni recording");
  cmd->add_option("IN", args->input, "skeleton-stream CSV")->required();
  cmd->add_option("-o,--output", args->output, "output .oni")->required();
  cmd->add_option("--noise", args->noise, "kinect (default) or none");
  cmd->add_option("--resolution", args->resolution, "320x240 (default) or 640x480");
  cmd->add_option("--distance", args->distance_m, "metres from the sensor, 2.0-2.5 (2.3)");
  cmd->add_option("--seed", args->seed, "noise seed (1)");
  cmd->callback([args, exit_status] { *exit_status = RunSynthDepth(*args); });
}

}  // namespace vt::cli
