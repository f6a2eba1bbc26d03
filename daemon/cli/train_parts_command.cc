// `vtherapist train-parts --manifest FILE --out MODEL [--trees N --depth D --seed S]`: the body
// part classifier of the depth tracker (issue #19), trained on the depth world's frames of a
// manifest's training rows (vision/part_training_set.h, vision/part_forest.h). Deterministic for
// a seed: the rows are rendered in parallel but collected in file order, and the forest does not
// depend on the number of threads.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <thread>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "daemon/cli/depth_world_input.h"
#include "daemon/cli/shipped_config_dir.h"
#include "vision/body_parts.h"
#include "vision/depth_manifest.h"
#include "vision/part_forest.h"
#include "vision/part_training_set.h"

namespace vt::cli {
namespace {

struct TrainPartsArgs {
  std::string manifest;
  std::string out;
  std::string data;
  std::string bodies;
  std::string split = "train";
  int trees = 3;
  int depth = 20;
  uint32_t seed = 1;
  int frame_step = 3;
  int pixels = 2000;
  int max_frames = 0;
  int variants = 1;
  int jobs = 1;
  double arm_jitter_deg = 0.0;
  bool occluders = false;
  bool rest_arm = false;
};

// Variant k of a training row (k = 0 is the row itself): the same recording and body in another
// world, so that the few training subjects are seen in every room, through both sensors, with
// other clothes, placements and passers-by. Fixed rules, so a manifest and a count name one set.
vision::DepthManifestRow VariantRow(const vision::DepthManifestRow& row, int k) {
  if (k == 0) return row;
  vision::DepthManifestRow out = row;
  out.seed = row.seed * 2654435761u + static_cast<uint32_t>(k);  // Knuth's multiplicative hash.
  // The first four SceneKinds, the rooms (an arms-in-front row goes round them too).
  constexpr int kScenes = 4;
  out.scene = static_cast<vision::SceneKind>((static_cast<int>(row.scene) + k) % kScenes);
  if (k % 2 == 1) {
    out.sensor = row.sensor == vision::DepthSensor::kTof ? vision::DepthSensor::kKinect1
                                                         : vision::DepthSensor::kTof;
  }
  return out;
}

// The training images of one row, or the reason it has none.
struct RowImages {
  std::vector<vision::PartTrainingImage> images;
  std::string error;
};

RowImages RowTrainingImages(const vision::DepthManifestRow& row, const TrainPartsArgs& args,
                            const std::string& manifest_name) {
  RowImages out;
  vision::TrainingAugmentation augmentation;
  augmentation.arm_jitter_rad = args.arm_jitter_deg * std::numbers::pi / 180.0;
  augmentation.occluders = args.occluders;
  augmentation.rest_arm = args.rest_arm;
  auto world = ManifestRowWorld(row, args.data, args.bodies, manifest_name, {}, augmentation);
  if (!world) {
    out.error = world.error().Message();
    return out;
  }
  vision::PartTrainingOptions options;
  options.frame_step = args.frame_step;
  options.max_frames = args.max_frames;
  vision::AppendPartTrainingImages(world->get(), options, &out.images);
  return out;
}

std::string Metadata(const TrainPartsArgs& args, size_t rows, size_t images) {
  std::ostringstream text;
  text << "made by: vtherapist train-parts\n"
       << "manifest: " << args.manifest << " (split " << args.split << ", " << rows
       << " worlds: each row in " << args.variants << " variants)\n"
       << "images: " << images << " (every " << args.frame_step << " frames, each also mirrored)\n";
  // Only when asked for, so a model trained without them keeps its metadata.
  if (args.arm_jitter_deg > 0.0) text << "arms turned up to: " << args.arm_jitter_deg << " deg\n";
  if (args.occluders) text << "boards held in front: yes\n";
  if (args.rest_arm) text << "the other arm resting across the body: in half the worlds\n";
  text << "trees: " << args.trees << "\ndepth: " << args.depth << "\nseed: " << args.seed
       << "\npixels per image: " << args.pixels << "\nclasses:";
  for (int part = 0; part < vision::kBodyPartClassCount; ++part) {
    text << " " << vision::BodyPartName(part);
  }
  text << "\n";
  return text.str();
}

int RunTrainParts(TrainPartsArgs args) {
  auto manifest = vision::ReadDepthManifest(args.manifest);
  if (!manifest) {
    const bool missing = manifest.error().line == 0;
    return Fail(missing ? kExitNoInput : kExitDataErr, manifest.error().Message());
  }
  const auto split = vision::DepthSplitFromName(args.split);
  if (!split) return Fail(kExitUsage, "--split must be train or validation, got " + args.split);
  if (args.jobs < 1 || args.trees < 1 || args.depth < 1 || args.frame_step < 1 || args.pixels < 1 ||
      args.variants < 1) {
    return Fail(kExitUsage,
                "--jobs, --trees, --depth, --frame-step, --pixels and --variants must be >= 1");
  }
  if (!(args.arm_jitter_deg >= 0.0 && args.arm_jitter_deg <= 90.0)) {
    return Fail(kExitUsage, "--arm-jitter must be between 0 and 90 degrees");
  }
  if (args.data.empty()) args.data = SharedDataDir();
  args.bodies = BodiesDir(args.bodies);

  std::vector<vision::DepthManifestRow> rows;
  for (const auto& row : manifest->rows) {
    if (row.split != *split || row.sensor == vision::DepthSensor::kCapsuleLegacy) continue;
    for (int k = 0; k < args.variants; ++k) rows.push_back(VariantRow(row, k));
  }
  if (rows.empty()) return Fail(kExitDataErr, args.manifest + ": no " + args.split + " rows");
  const auto start = std::chrono::steady_clock::now();
  std::vector<RowImages> per_row(rows.size());
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < rows.size(); i = next++) {
      per_row[i] = RowTrainingImages(rows[i], args, manifest->name);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < args.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& thread : threads) thread.join();
  std::vector<vision::PartTrainingImage> images;
  for (RowImages& row : per_row) {
    // A row that cannot be rendered stops the training: a model must say what it was made of.
    if (!row.error.empty()) return Fail(kExitDataErr, row.error);
    for (auto& image : row.images) images.push_back(std::move(image));
    row.images.clear();
  }
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "vtherapist: " << images.size() << " training images from " << rows.size()
            << " rows in " << render_s << " s\n";

  vision::PartForestOptions options;
  options.class_count = vision::kBodyPartClassCount;
  options.trees = args.trees;
  options.max_depth = args.depth;
  options.pixels_per_image = args.pixels;
  options.seed = args.seed;
  options.threads = args.jobs;
  auto forest = vision::PartForest::Train(images, options);
  if (!forest) return Fail(kExitDataErr, forest.error().Message());
  forest->metadata = Metadata(args, rows.size(), images.size());
  if (Status saved = forest->Save(args.out); !saved.ok()) {
    return Fail(kExitCantCreat, saved.error().Message());
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "vtherapist: wrote " << args.out << " (" << forest->tree_count() << " trees, "
            << forest->node_count() << " nodes) in " << total_s << " s\n";
  return kExitOk;
}

}  // namespace

void AddTrainPartsCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<TrainPartsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train-parts",
      "Train the depth tracker's body-part classifier (a randomized decision forest) on the "
      "depth world's frames of a manifest's training rows");
  cmd->add_option("--manifest", args->manifest, "manifest CSV (eval/depth-dev-set.csv)")
      ->required();
  cmd->add_option("--out", args->out, "the model file to write")->required();
  cmd->add_option("--trees", args->trees, "trees in the forest (3)");
  cmd->add_option("--depth", args->depth, "largest tree depth (20)");
  cmd->add_option("--seed", args->seed, "random seed (1)");
  cmd->add_option("--split", args->split, "the rows trained on: train (default) or validation");
  cmd->add_option("--frame-step", args->frame_step, "every n-th frame of a recording (3)");
  cmd->add_option("--pixels", args->pixels, "training pixels drawn per image (2000)");
  cmd->add_option("--max-frames", args->max_frames, "at most this many frames per recording");
  cmd->add_option("--variants", args->variants,
                  "worlds per row: the row's own and others in other rooms and sensors (1)");
  cmd->add_option("--jobs", args->jobs, "threads for rendering and training (1)");
  cmd->add_option("--arm-jitter", args->arm_jitter_deg,
                  "turn each arm about its shoulder by up to this many degrees, the forearm "
                  "by 0.6 of it, along slow curves: poses the subjects never held (0)");
  cmd->add_flag("--occluders", args->occluders,
                "hold boards in front of the body in about a quarter of the frames");
  cmd->add_flag("--rest-arm", args->rest_arm,
                "in half the worlds of a one-arm recording, rest the other arm across the front "
                "of the body");
  cmd->add_option("--data", args->data, "folder relative recordings are read from (shared/data)");
  cmd->add_option("--bodies", args->bodies,
                  "folder of *_hires.glb bodies ($VT_BODIES_DIR, else shared/assets/human)");
  cmd->callback([args, exit_status] { *exit_status = RunTrainParts(*args); });
}

}  // namespace vt::cli
