// `vtherapist eval-real-frames`: the tracker on real depth frames of people (../shared/data/
// depth-real, RealSense SR305 and OpenNI frames that come without ground truth), scored against
// hand annotations (eval/real-frames.csv, vision/frame_annotations.h) in the image plane.
//
// A frame is one still picture; it is given to the tracker five times, 1/30 s apart, as a person
// holding still would be, and the last frame's joints are scored. In a frame with several people,
// the tracked person is scored against the annotated one whose head is nearest its head.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "base/split.h"
#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "daemon/cli/shipped_config_dir.h"
#include "vision/depth_tracker.h"
#include "vision/frame_annotations.h"
#include "vision/part_forest.h"
#include "vision/raw_depth_frame.h"

namespace vt::cli {
namespace {

constexpr int kStillFrames = 5;

struct EvalRealFramesArgs {
  std::string annotations;
  std::string frames;
  std::string model;
  bool baseline = false;
};

// frames.csv of depth-real: the size and focal lengths of each frame, by file name.
Result<std::map<std::string, vision::RawDepthFrameLayout>> ReadFrameLayouts(
    const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path, 0, "cannot open"};
  std::map<std::string, vision::RawDepthFrameLayout> out;
  std::vector<std::string> header;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::vector<std::string> fields;
    for (std::string_view field : SplitFields(line)) fields.emplace_back(field);
    if (header.empty()) {
      header = fields;
      continue;
    }
    auto column = [&](const char* name) -> std::optional<std::string> {
      const auto at = std::find(header.begin(), header.end(), name);
      const size_t i = static_cast<size_t>(at - header.begin());
      if (at == header.end() || i >= fields.size()) return std::nullopt;
      return fields[i];
    };
    const auto file = column("file"), width = column("width"), height = column("height"),
               fx = column("fx"), fy = column("fy");
    if (!file || !width || !height || !fx || !fy) {
      return Error{path, number, "needs file, width, height, fx and fy"};
    }
    vision::RawDepthFrameLayout layout;
    try {
      layout.width = std::stoi(*width);
      layout.height = std::stoi(*height);
      layout.fx = std::stod(*fx);
      layout.fy = std::stod(*fy);
    } catch (const std::exception&) {
      return Error{path, number, "width, height, fx and fy must be numbers"};
    }
    // Every frame of depth-real is a true camera view (its README), none mirrored.
    layout.mirrored = false;
    out[*file] = layout;
  }
  return out;
}

struct JointScores {
  std::vector<double> errors_m;
  int missed = 0;  // annotated, but the frame or the joint not tracked
};

// The tracked body of a still frame.
vision::DepthTrackedBody TrackStill(const vision::DepthTrackerOptions& options,
                                    vision::DepthImage image) {
  vision::DepthTracker tracker(options);
  vision::DepthTrackedBody body;
  for (int k = 0; k < kStillFrames; ++k) {
    image.timestamp_us = static_cast<uint64_t>(k) * 33333;
    body = tracker.Track(image);
  }
  return body;
}

void PrintScores(const std::string& title, const std::map<std::string, JointScores>& scores,
                 int frames, int frames_tracked) {
  std::printf("%s: %d of %d frames tracked\n", title.c_str(), frames_tracked, frames);
  std::printf("%-14s %7s %7s %9s %9s %8s %7s\n", "joint", "scored", "missed", "mean cm",
              "median cm", "<=5 cm", "<=10 cm");
  JointScores all;
  auto line = [](const std::string& name, const JointScores& s) {
    std::vector<double> e = s.errors_m;
    std::sort(e.begin(), e.end());
    double mean = 0;
    for (double x : e) mean += x;
    const auto within = [&](double m) {
      return static_cast<int>(std::count_if(e.begin(), e.end(), [&](double x) { return x <= m; }));
    };
    if (e.empty()) {
      std::printf("%-14s %7d %7d %9s %9s %8s %7s\n", name.c_str(), 0, s.missed, "-", "-", "-", "-");
      return;
    }
    std::printf("%-14s %7zu %7d %9.1f %9.1f %8d %7d\n", name.c_str(), e.size(), s.missed,
                100.0 * mean / static_cast<double>(e.size()), 100.0 * e[e.size() / 2], within(0.05),
                within(0.10));
  };
  for (const auto& [joint, s] : scores) {
    line(joint, s);
    all.errors_m.insert(all.errors_m.end(), s.errors_m.begin(), s.errors_m.end());
    all.missed += s.missed;
  }
  line("all", all);
}

int RunEvalRealFrames(EvalRealFramesArgs args) {
  if (args.frames.empty()) args.frames = SharedDataDir() + "/depth-real";
  auto annotations = vision::ReadFrameAnnotations(args.annotations);
  if (!annotations) {
    return Fail(annotations.error().line == 0 ? kExitNoInput : kExitDataErr,
                annotations.error().Message());
  }
  auto layouts = ReadFrameLayouts(args.frames + "/frames.csv");
  if (!layouts) return Fail(kExitNoInput, layouts.error().Message());

  std::vector<std::pair<std::string, vision::DepthTrackerOptions>> setups(1);
  setups[0].first = "without a part model";
  if (!args.model.empty()) {
    auto model = vision::PartForest::Load(args.model);
    if (!model) return Fail(kExitDataErr, model.error().Message());
    setups[0].first = "with the part model " + args.model;
    setups[0].second.parts = std::make_shared<const vision::PartForest>(std::move(model).value());
    if (args.baseline) setups.push_back({"today's tracker (no part model)", {}});
  }

  // The annotations by frame, in file order.
  std::vector<std::string> files;
  std::map<std::string, std::vector<const vision::FrameAnnotation*>> by_file;
  for (const vision::FrameAnnotation& a : *annotations) {
    if (!by_file.count(a.file)) files.push_back(a.file);
    by_file[a.file].push_back(&a);
  }
  for (const std::string& file : files) {
    const auto layout = layouts->find(file);
    if (layout == layouts->end()) {
      return Fail(kExitDataErr, args.annotations + ":" + std::to_string(by_file[file][0]->line) +
                                    ": " + file + " is not in " + args.frames + "/frames.csv");
    }
    for (const vision::FrameAnnotation* a : by_file[file]) {
      if (a->u >= layout->second.width || a->v >= layout->second.height) {
        return Fail(kExitDataErr, args.annotations + ":" + std::to_string(a->line) +
                                      ": the pixel lies off the frame");
      }
    }
  }

  for (const auto& [title, options] : setups) {
    std::map<std::string, JointScores> scores;
    int tracked_frames = 0;
    for (const std::string& file : files) {
      const vision::RawDepthFrameLayout& layout = layouts->at(file);
      auto image = vision::ReadRawDepthFrame(args.frames + "/" + file, layout);
      if (!image) return Fail(kExitDataErr, image.error().Message());
      const vision::DepthTrackedBody body = TrackStill(options, *image);
      const auto& marks = by_file[file];
      // The annotated person this body is: the one whose head is nearest the tracked head.
      int person = marks.front()->person;
      double nearest = INFINITY;
      if (body.tracked) {
        ++tracked_frames;
        for (const vision::FrameAnnotation* a : marks) {
          if (a->joint != "Head") continue;
          const double e =
              vision::ImagePlaneErrorM(*image, layout, body.positions[a->tracker_joint], *a);
          if (e < nearest) nearest = e, person = a->person;
        }
      }
      for (const vision::FrameAnnotation* a : marks) {
        if (a->person != person) continue;
        const size_t j = a->tracker_joint;
        JointScores& s = scores[a->joint];
        if (!body.tracked || !vision::JointReported(body, j)) {
          ++s.missed;
          continue;
        }
        s.errors_m.push_back(vision::ImagePlaneErrorM(*image, layout, body.positions[j], *a));
      }
    }
    PrintScores(title, scores, static_cast<int>(files.size()), tracked_frames);
  }
  return kExitOk;
}

}  // namespace

void AddEvalRealFramesCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<EvalRealFramesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval-real-frames",
      "Track real depth frames of people (shared/data/depth-real) and score the joints against "
      "hand annotations in the image plane");
  cmd->add_option("--annotations", args->annotations, "annotations CSV (eval/real-frames.csv)")
      ->required();
  cmd->add_option("--frames", args->frames,
                  "folder of the .raw frames and their frames.csv (shared/data/depth-real)");
  cmd->add_option("--model", args->model, "the tracker's body-part model (vtherapist train-parts)");
  cmd->add_flag("--baseline", args->baseline,
                "with --model, also score the tracker without it on the same frames");
  cmd->callback([args, exit_status] { *exit_status = RunEvalRealFrames(*args); });
}

}  // namespace vt::cli
