// Forward kinematics and stream fitting on the real recordings.
#include <benchmark/benchmark.h>

#include "motion/bvh.h"
#include "motion/forward_kinematics.h"
#include "motion/skeleton_stream_csv.h"
#include "motion/stream_fitting.h"
#include "test_support.h"

namespace vt::motion {
namespace {

// One frame of forward kinematics of the 38-joint CMU skeleton (End Sites included).
void BM_ForwardKinematicsCmuFrame(benchmark::State& state) {
  auto doc = ReadBvhFile(test::SharedData("cmu_13_29.bvh"));
  if (!doc.ok()) {
    state.SkipWithError(doc.error().Message().c_str());
    return;
  }
  LocalPose local;
  ModelPose model;
  int frame = 0;
  for (auto _ : state) {
    doc->clip.FramePose(frame, &local);
    LocalToModel(doc->skeleton, local, &model);
    benchmark::DoNotOptimize(model.positions.data());
    frame = (frame + 1) % doc->clip.frame_count();
  }
  state.counters["joints"] = doc->skeleton.joint_count();
}
BENCHMARK(BM_ForwardKinematicsCmuFrame);

// Fitting a skeleton to the 505-frame KIMORE recording (25 Kinect joints), reported per frame.
void BM_FitKimorePerFrame(benchmark::State& state) {
  auto stream = ReadSkeletonStreamCsvFile(test::SharedData("kimore_es1_p1.csv"));
  if (!stream.ok()) {
    state.SkipWithError(stream.error().Message().c_str());
    return;
  }
  for (auto _ : state) {
    auto fit = FitSkeletonToStream(*stream);
    benchmark::DoNotOptimize(fit);
  }
  state.SetItemsProcessed(state.iterations() * stream->frame_count());
}
BENCHMARK(BM_FitKimorePerFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vt::motion
