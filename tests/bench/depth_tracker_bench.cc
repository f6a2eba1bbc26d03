// The depth path on one core: segmentation alone and the whole tracker (segmentation + fit) per
// frame, at 320x240 and 640x480, over a real recording (UI-PRMD m07, shoulder abduction)
// rendered with Kinect noise. Goal (issue #7): <= 8 ms per 320x240 frame.
#include <benchmark/benchmark.h>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_segmentation.h"
#include "vision/depth_synthesis.h"
#include "vision/depth_tracker.h"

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
