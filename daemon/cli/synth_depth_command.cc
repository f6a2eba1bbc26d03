// `vtherapist synth-depth IN.(csv|bvh) -o OUT.oni`: a recording rendered as the depth frames of a
// sensor, with the ground-truth skeleton in the sensor's frame (DESIGN.md, "Command-line
// contracts"): a skinned human body in a room through a sensor model (vision/depth_world.h), or
// the old capsule body (`--sensor capsule-legacy`, vision/depth_synthesis.h).
#include <cmath>
#include <iostream>
#include <memory>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "daemon/cli/depth_world_input.h"
#include "motion/skeleton_stream_csv.h"
#include "vision/body_variation.h"
#include "vision/depth_synthesis.h"
#include "vision/depth_world.h"
#include "vision/oni_writer.h"

namespace vt::cli {
namespace {

struct SynthDepthArgs {
  std::string input;
  std::string output;
  std::string body = "male_average";
  std::string scene = "standing";
  std::string sensor = "kinect1";
  std::string resolution = "320x240";
  std::string truth;
  std::string bodies;
  std::string bystander = "random";
  uint32_t seed = 1;
  // capsule-legacy only.
  std::string noise;
  double distance_m = 0.0;
};

int RunCapsuleLegacy(const SynthDepthArgs& args, const motion::SkeletonStream& stream,
                     const vision::DepthIntrinsics& intrinsics) {
  const std::string noise = args.noise.empty() ? "kinect" : args.noise;
  if (noise != "kinect" && noise != "none") {
    return Fail(kExitUsage, "--noise must be kinect or none, got " + noise);
  }
  const double distance = args.distance_m > 0.0 ? args.distance_m : 2.3;
  if (!(distance >= 2.0 && distance <= 2.5))
    return Fail(kExitUsage, "--distance must be 2.0..2.5 m");
  if (!args.truth.empty()) {
    return Fail(kExitUsage, "--truth needs a body sensor (kinect1 or tof), not capsule-legacy");
  }
  vision::DepthSynthesisOptions options;
  options.intrinsics = intrinsics;
  options.add_noise = noise == "kinect";
  options.seed = args.seed;
  const motion::SkeletonStream placed = vision::PlaceBeforeSensor(stream, distance);
  const auto frames = vision::SynthesizeDepth(placed, options);
  const int fps = static_cast<int>(std::lround(std::clamp(stream.NominalFps(), 1.0, 120.0)));
  auto written = vision::WriteOniFile(args.output, frames, fps);
  if (!written.ok()) return Fail(kExitCantCreat, written.error().Message());
  std::cerr << "vtherapist: wrote " << args.output << " (" << frames.size()
            << " depth frames of the capsule body, " << args.resolution << ", noise " << noise
            << ")\n";
  return kExitOk;
}

int RunSynthDepth(const SynthDepthArgs& args) {
  vision::DepthIntrinsics intrinsics;
  if (args.resolution == "320x240") {
    intrinsics.width = 320;
    intrinsics.height = 240;
  } else if (args.resolution == "640x480") {
    intrinsics.width = 640;
    intrinsics.height = 480;
  } else {
    return Fail(kExitUsage, "--resolution must be 320x240 or 640x480, got " + args.resolution);
  }
  const bool legacy = args.sensor == "capsule-legacy";
  if (!legacy && (!args.noise.empty() || args.distance_m > 0.0)) {
    return Fail(kExitUsage, "--noise and --distance are for --sensor capsule-legacy only");
  }
  vision::DepthWorldOptions options;
  options.intrinsics = intrinsics;
  options.seed = args.seed;
  options.body = args.body;
  options.bodies_dir = BodiesDir(args.bodies);
  if (!legacy) {
    auto sensor = vision::ParseDepthSensorKind(args.sensor);
    if (!sensor)
      return Fail(kExitUsage, "--sensor: " + sensor.error().reason + " or capsule-legacy");
    options.sensor = *sensor;
    if (args.scene == "random") {
      options.random_scene = true;
    } else {
      auto scene = vision::ParseSceneKind(args.scene);
      if (!scene) return Fail(kExitUsage, "--scene: " + scene.error().reason + " or random");
      options.scene = *scene;
    }
    if (args.bystander == "yes") {
      options.bystander = vision::BystanderChoice::kAlways;
    } else if (args.bystander == "no") {
      options.bystander = vision::BystanderChoice::kNever;
    } else if (args.bystander != "random") {
      return Fail(kExitUsage, "--bystander must be yes, no or random, got " + args.bystander);
    }
    if (args.body != "random") {
      if (auto name = vision::ParseBodyName(args.body); !name) {
        return Fail(kExitUsage, "--body: " + name.error().reason);
      }
    }
  }
  int status = kExitOk;
  const auto stream = LoadMotionStream(args.input, &status);
  if (!stream) return status;
  if (legacy) return RunCapsuleLegacy(args, *stream, intrinsics);

  auto world = vision::DepthWorld::Create(*stream, options, args.input);
  if (!world) {
    const bool body_file = world.error().file.ends_with(".glb");
    return Fail(body_file ? kExitNoInput : kExitDataErr, world.error().Message());
  }
  const vision::SynthesizedDepth synthesized = vision::RenderAll(world->get());
  auto written = vision::WriteOniFile(args.output, synthesized.frames,
                                      static_cast<int>(std::lround((*world)->fps())));
  if (!written.ok()) return Fail(kExitCantCreat, written.error().Message());
  if (!args.truth.empty()) {
    motion::SkeletonStream truth = synthesized.truth;
    truth.metadata.insert(truth.metadata.begin(),
                          {"source", "vtherapist synth-depth " + args.input + " (ground truth)"});
    truth.metadata.push_back({"world", (*world)->description()});
    auto truth_written = motion::WriteSkeletonStreamCsvFile(args.truth, truth);
    if (!truth_written.ok()) return Fail(kExitCantCreat, truth_written.error().Message());
  }
  std::cerr << "vtherapist: wrote " << args.output << " (" << synthesized.frames.size()
            << " depth frames, " << args.resolution << "; " << (*world)->description() << ")\n";
  return kExitOk;
}

}  // namespace

void AddSynthDepthCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<SynthDepthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth-depth",
      "Render a recording as the depth frames of a sensor (a dressed human body in a room, "
      "through a Kinect v1 or time-of-flight model, or the old capsule body) into an OpenNI2 "
      ".oni recording, with the ground-truth skeleton");
  cmd->add_option("IN", args->input, "recording (.csv skeleton stream or .bvh)")->required();
  cmd->add_option("-o,--output", args->output, "output .oni")->required();
  cmd->add_option("--body", args->body,
                  "body: a name (male_average, ...), a blend A+B@W, or random (male_average)");
  cmd->add_option("--scene", args->scene,
                  "standing (default), chair, wheelchair, table, arms-front (standing, facing "
                  "the sensor) or random (one of the first four)");
  cmd->add_option("--sensor", args->sensor, "kinect1 (default), tof or capsule-legacy");
  cmd->add_option("--resolution", args->resolution, "320x240 (default) or 640x480");
  cmd->add_option("--seed", args->seed, "draws body, clothes, room, placement and noise (1)");
  cmd->add_option("--truth", args->truth,
                  "write the body's skeleton in the sensor's frame to this CSV");
  cmd->add_option("--bodies", args->bodies,
                  "folder of *_hires.glb bodies ($VT_BODIES_DIR, else shared/assets/human)");
  cmd->add_option("--bystander", args->bystander,
                  "a second person walking behind: random (one world in three, default), yes, no");
  cmd->add_option("--noise", args->noise, "capsule-legacy: kinect (default) or none");
  cmd->add_option("--distance", args->distance_m,
                  "capsule-legacy: metres from the sensor, 2.0-2.5 (2.3)");
  cmd->callback([args, exit_status] { *exit_status = RunSynthDepth(*args); });
}

}  // namespace vt::cli
