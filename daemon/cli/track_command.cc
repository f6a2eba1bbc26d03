// `vtherapist track FILE.oni -o OUT.csv [--model MODEL]`: the depth tracker's skeleton stream for
// a recording, with the body-part model when given.
#include <filesystem>
#include <iostream>
#include <memory>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "hal/openni_depth_reader.h"
#include "motion/skeleton_stream_csv.h"
#include "vision/depth_tracker.h"

namespace vt::cli {
namespace {

struct TrackArgs {
  std::string input;
  std::string output;
  std::string model;
};

int RunTrack(const TrackArgs& args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(args.input, ec)) {
    return Fail(kExitNoInput, args.input + ": cannot open");
  }
  auto reader = hal::OpenNiDepthReader::Open(args.input);
  if (!reader.ok()) return Fail(kExitDataErr, reader.error().Message());
  vision::DepthTrackerOptions options;
  if (!args.model.empty()) {
    auto model = vision::PartForest::Load(args.model);
    if (!model) return Fail(kExitDataErr, model.error().Message());
    options.parts = std::make_shared<const vision::PartForest>(std::move(model).value());
  }
  vision::DepthTracker tracker(options);
  motion::SkeletonStream out;
  out.joint_names = vision::DepthTracker::JointNames();
  out.metadata = {{"source", "vtherapist track " + args.input},
                  {"units", "m"},
                  {"frame", "camera (x: sensor's left, y: up, z: from sensor toward the person)"}};
  vision::DepthImage image;
  int frames = 0, with_person = 0;
  double last_t = -1.0;
  for (;;) {
    std::string why;
    const hal::DepthReadStatus status = (*reader)->Read(2000, &image, &why);
    if (status == hal::DepthReadStatus::kEnded || status == hal::DepthReadStatus::kTimeout) break;
    if (status == hal::DepthReadStatus::kFailed) {
      return Fail(kExitDataErr, args.input + ": frame " + std::to_string(frames + 1) + ": " + why);
    }
    ++frames;
    const vision::DepthTrackedBody body = tracker.Track(image);
    double t = static_cast<double>(image.timestamp_us) / 1e6;
    // The format needs strictly increasing times; a repeated stamp moves on by a millisecond.
    if (t <= last_t) t = last_t + 1e-3;
    last_t = t;
    with_person += body.tracked ? 1 : 0;
    vision::AppendTrackedFrame(body, t, &out);
  }
  if (frames == 0) return Fail(kExitDataErr, args.input + ": no depth frame could be read");
  const double first = out.times.front();
  for (auto& t : out.times) t -= first;
  if (frames > 1) {
    out.metadata.push_back({"fps", std::to_string(static_cast<int>(std::lround(
                                       (frames - 1) / std::max(out.times.back(), 1e-6))))});
  }
  auto written = motion::WriteSkeletonStreamCsvFile(args.output, out);
  if (!written.ok()) return Fail(kExitCantCreat, written.error().Message());
  std::cerr << "vtherapist: wrote " << args.output << " (" << frames << " frames, a person in "
            << with_person << ")\n";
  return kExitOk;
}

}  // namespace

void AddTrackCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track",
      "Track the upper body in an OpenNI2 .oni depth recording and write the skeleton "
      "stream (Kinect v2 joint names)");
  cmd->add_option("FILE", args->input, "OpenNI2 recording (.oni)")->required();
  cmd->add_option("-o,--output", args->output, "output skeleton-stream CSV")->required();
  cmd->add_option("--model", args->model, "the body-part model (vtherapist train-parts)");
  cmd->callback([args, exit_status] { *exit_status = RunTrack(*args); });
}

}  // namespace vt::cli
