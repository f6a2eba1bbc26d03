// `vtherapist depth-picture FILE.oni --png OUT [--frame N] [--skeleton CSV] [--parts MODEL]`: one
// depth frame of a recording as a picture for a person to look at (near bright, far dark, holes
// black), with a skeleton stream's frame N and the person's pixels coloured by their body part
// beside it (drawn over a dimmed copy of the frame). No depth image is
// stored by it beyond that PNG, which is for synthetic recordings (the brief: never store images of
// a real person).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "hal/openni_depth_reader.h"
#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "render/png_io.h"
#include "vision/body_parts.h"
#include "vision/depth_segmentation.h"
#include "vision/part_forest.h"
#include "vision/part_proposals.h"

namespace vt::cli {
namespace {

struct DepthPictureArgs {
  std::string input;
  std::string png;
  std::string skeleton;
  std::string parts;
  int frame = 0;
};

void Put(render::Image* image, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
  if (x < 0 || y < 0 || x >= image->width || y >= image->height) return;
  uint8_t* p = &image->rgba[(static_cast<size_t>(y) * image->width + x) * 4];
  p[0] = r;
  p[1] = g;
  p[2] = b;
  p[3] = 255;
}

void Line(render::Image* image, Eigen::Vector2d a, Eigen::Vector2d b) {
  const int steps = static_cast<int>(std::ceil((b - a).norm())) + 1;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    Put(image, static_cast<int>(p.x()), static_cast<int>(p.y()), 255, 60, 40);
  }
}

// A colour per body part (vision/body_parts.h): the left side warm, the right cool, the middle
// grey to white, clutter dark.
constexpr uint8_t kPartColours[vision::kBodyPartClassCount][3] = {
    {250, 250, 250}, {200, 200, 200}, {150, 150, 150}, {110, 110, 110},  // head .. torso lower
    {255, 60, 60},   {255, 140, 0},   {255, 220, 0},   {200, 255, 0},
    {255, 0, 200},   {160, 0, 80},  // left shoulder .. hand
    {0, 120, 255},   {0, 200, 255},   {0, 255, 180},   {0, 255, 60},
    {120, 80, 255},  {40, 0, 160},                                     // right shoulder .. hand
    {90, 60, 30},    {0, 90, 0},      {70, 40, 70},    {30, 30, 30}};  // legs .. background

// Colours the person's pixels of `depth` (the tracker's segmentation) by their most likely part
// under `forest`, in the panel of `image` that starts at column `x0`.
void DrawParts(const vision::PartForest& forest, const vision::DepthImage& depth, int scale, int x0,
               render::Image* image) {
  const vision::PersonSegment person = vision::SegmentPerson(depth);
  if (!person.found) return;
  const vision::ClassifiedPixels classified =
      vision::ClassifyPersonPixels(forest, depth, person.mask, 1);
  for (size_t i = 0; i < classified.size(); ++i) {
    int best = 0;
    for (int part = 1; part < vision::kBodyPartClassCount; ++part) {
      if (classified.probability(i, part) > classified.probability(i, best)) best = part;
    }
    const int u = classified.pixels[i] % depth.width();
    const int v = classified.pixels[i] / depth.width();
    const uint8_t* c = kPartColours[best];
    for (int dy = 0; dy < scale; ++dy) {
      for (int dx = 0; dx < scale; ++dx)
        Put(image, x0 + u * scale + dx, v * scale + dy, c[0], c[1], c[2]);
    }
  }
}

// Depth as a picture at `scale` times its size: the frame's valid depths spread from bright
// (near) to dark (far), warm to cool so that near surfaces stand out.
render::Image DepthToImage(const vision::DepthImage& depth, int scale) {
  uint16_t low = 65535, high = 0;
  for (uint16_t mm : depth.depth_mm) {
    if (mm == 0) continue;
    low = std::min(low, mm);
    high = std::max(high, mm);
  }
  render::Image image;
  image.Resize(depth.width() * scale, depth.height() * scale);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint16_t mm = depth.at(x / scale, y / scale);
      if (mm == 0) {
        Put(&image, x, y, 0, 0, 0);
        continue;
      }
      const double t = high > low ? static_cast<double>(mm - low) / (high - low) : 0.0;
      const double bright = 1.0 - 0.8 * t;
      Put(&image, x, y, static_cast<uint8_t>(255 * bright), static_cast<uint8_t>(230 * bright),
          static_cast<uint8_t>(255 * bright * (0.55 + 0.45 * t)));
    }
  }
  return image;
}

int RunDepthPicture(const DepthPictureArgs& args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(args.input, ec)) {
    return Fail(kExitNoInput, args.input + ": cannot open");
  }
  if (args.frame < 0) return Fail(kExitUsage, "--frame must be 0 or more");
  auto reader = hal::OpenNiDepthReader::Open(args.input);
  if (!reader.ok()) return Fail(kExitDataErr, reader.error().Message());
  vision::DepthImage depth;
  for (int f = 0; f <= args.frame; ++f) {
    std::string why;
    const hal::DepthReadStatus status = (*reader)->Read(2000, &depth, &why);
    if (status == hal::DepthReadStatus::kFailed) {
      return Fail(kExitDataErr, args.input + ": frame " + std::to_string(f + 1) + ": " + why);
    }
    if (status != hal::DepthReadStatus::kFrame) {
      return Fail(kExitDataErr, args.input + ": has no frame " + std::to_string(args.frame));
    }
  }
  const int scale = depth.width() < 640 ? 2 : 1;
  const render::Image frame = DepthToImage(depth, scale);
  render::Image image = frame;
  std::optional<vision::PartForest> forest;
  if (!args.parts.empty()) {
    auto loaded = vision::PartForest::Load(args.parts);
    if (!loaded) return Fail(kExitDataErr, loaded.error().Message());
    if (loaded->class_count() != vision::kBodyPartClassCount) {
      return Fail(kExitDataErr, args.parts + ": not a body-part model (" +
                                    std::to_string(loaded->class_count()) + " classes)");
    }
    forest = std::move(loaded).value();
  }
  if (!args.skeleton.empty() || forest) {
    // Two panels: the frame as the sensor gave it, and beside it the parts and the skeleton over
    // a dimmed copy.
    image.Resize(2 * frame.width, frame.height);
    for (int y = 0; y < frame.height; ++y) {
      for (int x = 0; x < frame.width; ++x) {
        const uint8_t* p = &frame.rgba[(static_cast<size_t>(y) * frame.width + x) * 4];
        Put(&image, x, y, p[0], p[1], p[2]);
        Put(&image, frame.width + x, y, static_cast<uint8_t>(p[0] / 2),
            static_cast<uint8_t>(p[1] / 2), static_cast<uint8_t>(p[2] / 2));
      }
    }
    if (forest) DrawParts(*forest, depth, scale, frame.width, &image);
  }
  if (!args.skeleton.empty()) {
    auto stream = motion::ReadSkeletonStreamCsvFile(args.skeleton);
    if (!stream.ok()) return Fail(kExitDataErr, stream.error().Message());
    if (args.frame >= stream->frame_count()) {
      return Fail(kExitDataErr, args.skeleton + ": has no frame " + std::to_string(args.frame));
    }
    auto pixel = [&](int joint) -> std::optional<Eigen::Vector2d> {
      if (joint < 0 || !stream->is_tracked(args.frame, joint)) return std::nullopt;
      const Eigen::Vector3d& p = stream->position(args.frame, joint);
      if (!(p.z() > 0.0)) return std::nullopt;
      return Eigen::Vector2d(depth.intrinsics.Project(p) * scale +
                             Eigen::Vector2d(frame.width, 0.0));
    };
    for (int j = 0; j < stream->joint_count(); ++j) {
      const std::string& name = stream->joint_names[static_cast<size_t>(j)];
      const auto here = pixel(j);
      if (!here) continue;
      const auto parent = pixel(stream->JointIndex(motion::KinectJointParent(name)));
      if (parent) Line(&image, *parent, *here);
    }
    for (int j = 0; j < stream->joint_count(); ++j) {
      const auto here = pixel(j);
      if (!here) continue;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          Put(&image, static_cast<int>(here->x()) + dx, static_cast<int>(here->y()) + dy, 40, 200,
              255);
        }
      }
    }
  }
  if (Status written = render::WritePng(image, args.png); !written.ok()) {
    return Fail(kExitCantCreat, written.error().Message());
  }
  return kExitOk;
}

}  // namespace

void AddDepthPictureCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<DepthPictureArgs>();
  CLI::App* cmd = app.add_subcommand(
      "depth-picture",
      "Draw one depth frame of an .oni recording as a PNG (near bright, holes black), "
      "optionally with a skeleton stream's frame beside it");
  cmd->add_option("FILE", args->input, "the .oni recording")->required();
  cmd->add_option("--png", args->png, "output PNG")->required();
  cmd->add_option("--frame", args->frame, "frame index, from 0 (0)");
  cmd->add_option("--skeleton", args->skeleton, "skeleton-stream CSV whose frame to draw");
  cmd->add_option("--parts", args->parts,
                  "body-part model (train-parts): colour the person's pixels by their part");
  cmd->callback([args, exit_status] { *exit_status = RunDepthPicture(*args); });
}

}  // namespace vt::cli
