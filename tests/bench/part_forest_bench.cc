// The body-part forest (vision/part_forest.h) on one core: ClassifyPixels of 10,000 pixels with 3
// trees grown to depth 20, at 320x240 and 640x480 (goal, issue #19: well under 2 ms, in a tracker
// budget of 4 ms a frame), Classify pixel by pixel, reading the model, and training. The model is
// trained here on noisy synthetic scenes of discs and squares (tests/vision/part_forest_scenes.h).
// The time grows with the levels a pixel walks, which the counter `levels` gives (the mean per
// pixel and tree; 20 is the deepest): here most walks end well above depth 20, so compare
// ns_per_pixel_tree / levels, the cost of one level, with other models.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../vision/part_forest_scenes.h"
#include "vision/part_forest.h"
#include "vision/part_forest_probe.h"

namespace vt::vision {
namespace {

std::vector<PartTrainingImage> NoisyScenes(int count, uint32_t seed, int width) {
  std::mt19937 rng(seed);
  std::vector<PartTrainingImage> images;
  for (int i = 0; i < count; ++i) {
    test::ShapeScene scene = test::RandomShapeScene(&rng);
    scene.noise_mm = 15.0;
    scene.noise_seed = seed * 1000 + static_cast<uint32_t>(i);
    images.push_back(test::RenderShapeScene(scene, test::SceneIntrinsics(width)));
  }
  return images;
}

const PartForest& DeepForest() {
  static const PartForest* forest = [] {
    PartForestOptions options;
    options.class_count = test::kShapeClassCount;
    options.trees = 3;
    options.max_depth = 20;
    options.min_samples_split = 4;
    options.pixels_per_image = 1500;
    options.candidate_features = 40;
    options.max_offset_m = 0.35;
    options.threads = 2;
    return new PartForest(*PartForest::Train(NoisyScenes(30, 1, 320), options));
  }();
  return *forest;
}

// A held-out frame at `width` and 10,000 of its pixels: every shape pixel, then wall pixels drawn
// at random (what the tracker classifies is the person and what touches it).
struct Frame {
  PartTrainingImage image;
  std::vector<int> pixels;
};

const Frame& TestFrame(int width) {
  static Frame frames[2];
  Frame& frame = frames[width == 320 ? 0 : 1];
  if (frame.pixels.empty()) {
    frame.image = NoisyScenes(1, 99, width)[0];
    std::vector<int> wall;
    for (size_t i = 0; i < frame.image.labels.size(); ++i) {
      (frame.image.labels[i] == test::kWallClass ? wall : frame.pixels)
          .push_back(static_cast<int>(i));
    }
    std::mt19937 rng(3);
    std::shuffle(wall.begin(), wall.end(), rng);
    frame.pixels.resize(std::min<size_t>(frame.pixels.size(), 10000));
    for (size_t i = 0; frame.pixels.size() < 10000; ++i) frame.pixels.push_back(wall[i]);
  }
  return frame;
}

// Mean split levels walked per pixel and tree.
double MeanLevels(const PartForest& forest, const Frame& frame) {
  using part_forest_internal::ProbeImage;
  using part_forest_internal::ProbeOrigin;
  const ProbeImage image = ProbeImage::Of(frame.image.depth);
  double levels = 0.0;
  for (const PartForestTree& tree : forest.trees()) {
    for (const int pixel : frame.pixels) {
      const ProbeOrigin at = ProbeOrigin::At(image, pixel % image.width, pixel / image.width);
      for (int32_t node = tree.splits.empty() ? -1 : 0; node >= 0; levels += 1.0) {
        const PartForestSplit& s = tree.splits[static_cast<size_t>(node)];
        node = part_forest_internal::Response(image, at, part_forest_internal::Offsets(s)) <
                       s.threshold_mm
                   ? s.left
                   : s.right;
      }
    }
  }
  return levels / (static_cast<double>(frame.pixels.size()) * forest.tree_count());
}

void BM_PartForestClassifyPixels(benchmark::State& state) {
  const PartForest& forest = DeepForest();
  const Frame& frame = TestFrame(static_cast<int>(state.range(0)));
  std::vector<float> posteriors;
  for (auto _ : state) {
    forest.ClassifyPixels(frame.image.depth, frame.pixels, &posteriors);
    benchmark::DoNotOptimize(posteriors.data());
  }
  const double walks = static_cast<double>(frame.pixels.size()) * forest.tree_count() *
                       static_cast<double>(state.iterations());
  state.counters["ns_per_pixel_tree"] =
      benchmark::Counter(walks * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["levels"] = MeanLevels(forest, frame);
  state.counters["depth"] = forest.depth();
  state.counters["nodes"] = static_cast<double>(forest.node_count());
  state.SetItemsProcessed(static_cast<int64_t>(frame.pixels.size()) * state.iterations());
}
BENCHMARK(BM_PartForestClassifyPixels)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

// The same pixels one Classify call each.
void BM_PartForestClassify(benchmark::State& state) {
  const PartForest& forest = DeepForest();
  const Frame& frame = TestFrame(320);
  std::vector<float> posterior(static_cast<size_t>(forest.class_count()));
  const int width = frame.image.depth.width();
  for (auto _ : state) {
    for (const int pixel : frame.pixels) {
      forest.Classify(frame.image.depth, pixel % width, pixel / width, posterior.data());
      benchmark::DoNotOptimize(posterior.data());
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(frame.pixels.size()) * state.iterations());
}
BENCHMARK(BM_PartForestClassify)->Unit(benchmark::kMillisecond);

void BM_PartForestParse(benchmark::State& state) {
  const std::vector<uint8_t> bytes = DeepForest().Serialize();
  for (auto _ : state) {
    benchmark::DoNotOptimize(PartForest::Parse(bytes.data(), bytes.size(), "bench.forest"));
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes.size()) * state.iterations());
  state.counters["file_bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_PartForestParse)->Unit(benchmark::kMillisecond);

// One tree on 20 160x120 scenes, 500 pixels each; `evaluations` are sample x candidate responses.
void BM_PartForestTrain(benchmark::State& state) {
  static const std::vector<PartTrainingImage> images = NoisyScenes(20, 5, 160);
  PartForestOptions options;
  options.class_count = test::kShapeClassCount;
  options.trees = 1;
  options.min_samples_split = 4;
  options.pixels_per_image = 500;
  options.candidate_features = 100;
  options.max_offset_m = 0.35;
  for (auto _ : state) benchmark::DoNotOptimize(PartForest::Train(images, options));
}
BENCHMARK(BM_PartForestTrain)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vt::vision
