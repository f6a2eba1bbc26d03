// The depth path on one core: segmentation alone and the whole tracker (segmentation + fit) per
// frame, at 320x240 and 640x480, over a real recording (UI-PRMD m07, shoulder abduction)
// rendered with Kinect noise. Goal (issue #7): <= 8 ms per 320x240 frame.
//
// And the tracker with the shipped body-part model (issue #19; goal <= 4 ms per 320x240 frame
// and <= 10 ms per 640x480, everything included), against the fit alone and the forest alone, on
// the same recording rendered through the depth world (a human body in a room, Kinect v1 model).
#include <benchmark/benchmark.h>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_segmentation.h"
#include "vision/depth_synthesis.h"
#include "vision/depth_tracker.h"
#include "vision/depth_world.h"
#include "vision/part_forest.h"
#include "vision/part_proposals.h"

namespace vt::vision {
namespace {

const std::vector<DepthImage>& Frames(int width) {
  static std::vector<DepthImage> qvga, vga;
  std::vector<DepthImage>& out = width == 320 ? qvga : vga;
  if (out.empty()) {
    auto stream =
        motion::ReadSkeletonStreamCsvFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
    DepthSynthesisOptions options;
    options.intrinsics.width = width;
    options.intrinsics.height = width * 3 / 4;
    out = SynthesizeDepth(PlaceBeforeSensor(*stream), options);
  }
  return out;
}

void BM_DepthSegmentation(benchmark::State& state) {
  const auto& frames = Frames(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SegmentPerson(frames[i++ % frames.size()]));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_DepthSegmentation)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

void BM_DepthTracker(benchmark::State& state) {
  const auto& frames = Frames(static_cast<int>(state.range(0)));
  DepthTracker tracker;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.Track(frames[i++ % frames.size()]));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_DepthTracker)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

// The recording through the depth world at `width` (4:3), frames 0..59.
const std::vector<DepthImage>& WorldFrames(int width) {
  static std::vector<DepthImage> qvga, vga;
  std::vector<DepthImage>& out = width == 320 ? qvga : vga;
  if (out.empty()) {
    auto stream =
        motion::ReadSkeletonStreamCsvFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
    DepthWorldOptions options;
    options.bodies_dir = test::SharedDataDir() + "/../assets/human";
    options.body = "male_thin";
    options.seed = 3;
    options.intrinsics.width = width;
    options.intrinsics.height = width * 3 / 4;
    auto world = DepthWorld::Create(*stream, options, "uiprmd m07");
    if (!world) return out;
    for (int f = 0; f < std::min(60, (*world)->frame_count()); ++f) {
      out.push_back((*world)->Render(f));
    }
  }
  return out;
}

std::shared_ptr<const PartForest> ShippedModel() {
  static const std::shared_ptr<const PartForest> model = [] {
    auto loaded = PartForest::Load(test::ConfigDir() + "/models/body-parts.forest");
    return loaded ? std::make_shared<const PartForest>(std::move(loaded).value()) : nullptr;
  }();
  return model;
}

// The whole tracker on the depth world's frames: with the shipped model (range(1) = 1) or the
// fit alone (0).
void BM_DepthTrackerHuman(benchmark::State& state) {
  const auto& frames = WorldFrames(static_cast<int>(state.range(0)));
  DepthTrackerOptions options;
  if (state.range(1) != 0) {
    options.parts = ShippedModel();
    if (!options.parts) {
      state.SkipWithError("config/models/body-parts.forest cannot be read");
      return;
    }
  }
  DepthTracker tracker(options);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.Track(frames[i++ % frames.size()]));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_DepthTrackerHuman)
    ->Args({320, 0})
    ->Args({320, 1})
    ->Args({640, 0})
    ->Args({640, 1})
    ->Unit(benchmark::kMillisecond);

// The forest alone: the person's pixels (every second one) classified, segmentation not counted.
void BM_PartClassification(benchmark::State& state) {
  const auto& frames = WorldFrames(static_cast<int>(state.range(0)));
  const auto model = ShippedModel();
  if (!model || frames.empty()) {
    state.SkipWithError("no model or no frames");
    return;
  }
  std::vector<PersonSegment> segments;
  for (const DepthImage& frame : frames) segments.push_back(SegmentPerson(frame));
  size_t i = 0, pixels = 0;
  for (auto _ : state) {
    const size_t f = i++ % frames.size();
    const ClassifiedPixels classified = ClassifyPersonPixels(*model, frames[f], segments[f].mask,
                                                             std::max(2, frames[f].width() / 160));
    pixels += classified.size();
    benchmark::DoNotOptimize(classified.posteriors.data());
  }
  state.counters["pixels"] =
      benchmark::Counter(static_cast<double>(pixels) / static_cast<double>(state.iterations()));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_PartClassification)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

void BM_DepthSynthesis(benchmark::State& state) {
  auto stream =
      motion::ReadSkeletonStreamCsvFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
  motion::SkeletonStream placed = PlaceBeforeSensor(*stream);
  placed.times.resize(1);
  placed.positions.resize(static_cast<size_t>(placed.joint_count()));
  placed.tracked.resize(static_cast<size_t>(placed.joint_count()));
  for (auto _ : state) benchmark::DoNotOptimize(SynthesizeDepth(placed, {}));
}
BENCHMARK(BM_DepthSynthesis)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vt::vision
