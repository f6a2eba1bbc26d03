// Exercise analysis (paper §3-4) and the parameterized player's per-tick sampling.
#include <benchmark/benchmark.h>

#include "motion/bvh.h"
#include "motion/exercise_analysis.h"
#include "motion/motion_file.h"
#include "motion/parameterized_player.h"
#include "test_support.h"

namespace vt::motion {
namespace {

// The whole analysis (FK, arm detection, apices, constraints per phase) of the 10.6 s, 30 Hz
// WMFT task 2 recording (318 frames, fitted 27-joint skeleton).
void BM_AnalyzeKinect10s30Hz(benchmark::State& state) {
  auto file = ReadMotionFile(test::SharedData("wmft_s01_healthy_task02.csv"));
  if (!file.ok()) {
    state.SkipWithError(file.error().Message().c_str());
    return;
  }
  for (auto _ : state) {
    auto analysis = AnalyzeExercise(file->document.skeleton, file->document.clip);
    benchmark::DoNotOptimize(analysis);
  }
  state.counters["frames"] = file->document.clip.frame_count();
}
BENCHMARK(BM_AnalyzeKinect10s30Hz)->Unit(benchmark::kMillisecond);

// The same on the 38 s, 120 Hz CMU BVH (4593 frames, 38 joints).
void BM_AnalyzeCmu38s120Hz(benchmark::State& state) {
  auto doc = ReadBvhFile(test::SharedData("cmu_13_29.bvh"));
  if (!doc.ok()) {
    state.SkipWithError(doc.error().Message().c_str());
    return;
  }
  for (auto _ : state) {
    auto analysis = AnalyzeExercise(doc->skeleton, doc->clip);
    benchmark::DoNotOptimize(analysis);
  }
  state.counters["frames"] = doc->clip.frame_count();
}
BENCHMARK(BM_AnalyzeCmu38s120Hz)->Unit(benchmark::kMillisecond);

// One tick of the player: the pose at a time, on the KIMORE skeleton (25 Kinect joints plus
// the two collar joints), cycling through every phase of a 3-repetition prescription.
void BM_PlayerSamplePerTick(benchmark::State& state) {
  auto kimore = ReadMotionFile(test::SharedData("kimore_es1_p1.csv"));
  if (!kimore.ok()) {
    state.SkipWithError(kimore.error().Message().c_str());
    return;
  }
  // KIMORE is a continuous recording of 4 repetitions; its first one is the exercise.
  const Clip clip = kimore->document.clip.Slice(0, 130);
  auto analysis = AnalyzeExercise(kimore->document.skeleton, clip);
  if (!analysis.ok() || !analysis->parameterizable) {
    state.SkipWithError("the KIMORE repetition is not parameterizable");
    return;
  }
  auto player =
      ParameterizedPlayer::Prepare(kimore->document.skeleton, clip, *analysis,
                                   {.amplitude = 0.8, .hold_s = 2, .wait_s = 1, .repetitions = 3});
  if (!player.ok()) {
    state.SkipWithError(player.error().Message().c_str());
    return;
  }
  LocalPose pose;
  pose.Resize(kimore->document.skeleton.joint_count());
  double t = 0;
  for (auto _ : state) {
    player->Sample(t, &pose);
    benchmark::DoNotOptimize(pose.rotations.data());
    t += 1.0 / 30;
    if (t > player->duration()) t = 0;
  }
  state.counters["joints"] = kimore->document.skeleton.joint_count();
}
BENCHMARK(BM_PlayerSamplePerTick);

}  // namespace
}  // namespace vt::motion
