#include "motion/parameterized_player.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "motion/breathing.h"
#include "motion/forward_kinematics.h"
#include "motion/motion_file.h"
#include "motion/resample.h"
#include "motion/smoothing.h"
#include "synthetic_exercise.h"
#include "test_support.h"

namespace vt::motion {
namespace {

TEST(BreathingOffset, FollowsThePapersFunction) {
  // d < 1: d sin(t pi / d), one hump.
  EXPECT_NEAR(BreathingOffset(0.25, 0.5), 0.5, 1e-12);
  // d >= 1: sin(t pi / (d / floor(d))): 2.5 s gives two half-waves of 1.25 s.
  EXPECT_NEAR(BreathingOffset(0.625, 2.5), 1.0, 1e-12);
  EXPECT_NEAR(BreathingOffset(1.875, 2.5), -1.0, 1e-12);
  // Zero at both ends, and outside.
  for (double d : {0.3, 1.0, 2.5, 7.2}) {
    EXPECT_NEAR(BreathingOffset(0.0, d), 0.0, 1e-12);
    EXPECT_NEAR(BreathingOffset(d, d), 0.0, 1e-12);
    EXPECT_NEAR(BreathingOffset(d - 1e-9, d), 0.0, 1e-6);
  }
  EXPECT_EQ(BreathingOffset(1.0, 0.0), 0.0);
}

TEST(Prescription, RejectsOutOfRangeParameters) {
  EXPECT_TRUE(ValidatePrescription({}).ok());
  EXPECT_EQ(ValidatePrescription({.amplitude = 0}).error().reason, "amplitude must be in (0, 1]");
  EXPECT_FALSE(ValidatePrescription({.amplitude = 1.01}).ok());
  EXPECT_FALSE(ValidatePrescription({.hold_s = -1}).ok());
  EXPECT_FALSE(ValidatePrescription({.wait_s = std::nan("")}).ok());
  EXPECT_FALSE(ValidatePrescription({.speed = 0}).ok());
  EXPECT_FALSE(ValidatePrescription({.repetitions = 0}).ok());
}

struct Played {
  std::vector<Eigen::Vector3d> model;  // frame-major model positions
  int joints = 0;
  int frames = 0;
};

Played Play(const Skeleton& skeleton, const ParameterizedPlayer& player, double fps) {
  const Clip out = RenderPlayback(player, skeleton.joint_count(), fps);
  return {ClipModelPositions(skeleton, out), skeleton.joint_count(), out.frame_count()};
}

TEST(ParameterizedPlayer, TimelineOfPhasesAndRepetitions) {
  const auto ex = test::MakeAbduction();
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok() && analysis->parameterizable);
  auto player = ParameterizedPlayer::Prepare(
      ex.skeleton, ex.clip, *analysis,
      {.amplitude = 1.0, .hold_s = 2.0, .wait_s = 1.5, .speed = 1.0, .repetitions = 3});
  ASSERT_TRUE(player.ok()) << player.error().Message();
  const double init = player->init_duration(), ret = player->return_duration();
  EXPECT_NEAR(init, analysis->apex.apex1 / 30.0, 1e-9);
  EXPECT_NEAR(player->duration(), 3 * (init + 2.0 + ret) + 2 * 1.5, 1e-9);
  EXPECT_EQ(player->StateAt(0.1).phase, PlaybackPhase::kInit);
  EXPECT_EQ(player->StateAt(init + 1.0).phase, PlaybackPhase::kHold);
  EXPECT_EQ(player->StateAt(init + 2.0 + ret / 2).phase, PlaybackPhase::kReturn);
  const PlaybackState wait = player->StateAt(init + 2.0 + ret + 0.5);
  EXPECT_EQ(wait.phase, PlaybackPhase::kWait);
  EXPECT_NEAR(wait.phase_time_s, 0.5, 1e-9);
  EXPECT_EQ(player->StateAt(init + 2.0 + ret + 1.5 + 0.1).repetition, 1);
  EXPECT_EQ(player->StateAt(player->duration() + 1).phase, PlaybackPhase::kDone);
}

TEST(ParameterizedPlayer, RefusesAMotionThatCannotBeParameterized) {
  const auto ex = test::MakeAbduction();
  ExerciseAnalysis analysis;
  analysis.reason = "no apex";
  auto player = ParameterizedPlayer::Prepare(ex.skeleton, ex.clip, analysis, {});
  ASSERT_FALSE(player.ok());
  EXPECT_EQ(player.error().reason, "the exercise cannot be parameterized: no apex");
}

TEST(ParameterizedPlayer, BreathesDuringTheHoldAndEndsAtZero) {
  const auto ex = test::MakeAbduction();
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok());
  auto player = ParameterizedPlayer::Prepare(ex.skeleton, ex.clip, *analysis, {.hold_s = 3.0});
  ASSERT_TRUE(player.ok());
  const int spine = ex.skeleton.Find("SpineMid");
  LocalPose start, middle, end;
  const double hold_start = player->init_duration();
  player->Sample(hold_start, &start);
  player->Sample(hold_start + 0.5, &middle);  // first half-wave of 1 s peaks at 0.5 s
  player->Sample(hold_start + 3.0 - 1e-9, &end);
  EXPECT_NEAR(start.rotations[spine].angularDistance(middle.rotations[spine]),
              kBreathingAmplitudeRad, 1e-6);
  EXPECT_NEAR(start.rotations[spine].angularDistance(end.rotations[spine]), 0.0, 1e-6);
}

// The real shipped recording and the must-show checks of the analysis issue.
class RealExercisePlayback : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    auto file = ReadMotionFile(test::SharedData(GetParam()));
    ASSERT_TRUE(file.ok()) << file.error().Message();
    skeleton_ = file->document.skeleton;
    clip_ = ResampleAtTimes(file->document.clip, file->frame_times, file->document.clip.fps());
    auto analysis = AnalyzeExercise(skeleton_, clip_);
    ASSERT_TRUE(analysis.ok());
    ASSERT_TRUE(analysis->parameterizable) << analysis->reason;
    analysis_ = *analysis;
    input_ = ClipModelPositions(skeleton_, clip_);
  }
  double LargestInputStep() const {
    const int n = skeleton_.joint_count();
    double step = 0;
    for (int f = 1; f < clip_.frame_count(); ++f) {
      for (int j = 0; j < n; ++j)
        step = std::max(step, (input_[f * n + j] - input_[(f - 1) * n + j]).norm());
    }
    return step;
  }
  Skeleton skeleton_;
  Clip clip_;
  ExerciseAnalysis analysis_;
  std::vector<Eigen::Vector3d> input_;
};

TEST_P(RealExercisePlayback, AmplitudeHoldSpeedAndSmoothness) {
  const double fps = clip_.fps();
  const int wrist = analysis_.effector;
  auto player = ParameterizedPlayer::Prepare(skeleton_, clip_, analysis_,
                                             {.amplitude = 0.8, .hold_s = 2.0, .wait_s = 1.0});
  ASSERT_TRUE(player.ok()) << player.error().Message();
  const Played out = Play(skeleton_, *player, fps);
  auto wrist_at = [&](int f) { return out.model[f * out.joints + wrist]; };

  // a = 0.8: the motion goes into the hold where 80 % +- 2 % of the original init path lies
  // behind it. The held wrist is located on the original init trajectory (smoothed as the
  // analysis smooths it, so sensor jitter does not count as travel) by nearest point, and the
  // path up to there is compared with the whole init path.
  int hold_start = 0;
  while (player->StateAt(hold_start / fps).phase == PlaybackPhase::kInit) ++hold_start;
  const std::vector<Eigen::Vector3d> original = MovingMean(
      std::vector<Eigen::Vector3d>(analysis_.effector_path.begin(),
                                   analysis_.effector_path.begin() + analysis_.apex.apex1 + 1),
      5);
  const Eigen::Vector3d held = wrist_at(hold_start);
  double best = 1e9, travelled = 0, along = 0;
  for (size_t i = 1; i < original.size(); ++i) {
    const Eigen::Vector3d seg = original[i] - original[i - 1];
    const double u = std::clamp((held - original[i - 1]).dot(seg) / seg.squaredNorm(), 0.0, 1.0);
    const double d = (original[i - 1] + u * seg - held).norm();
    if (d < best) {
      best = d;
      travelled = along + u * seg.norm();
    }
    along += seg.norm();
  }
  EXPECT_NEAR(travelled / along, 0.8, 0.02);
  EXPECT_LT(best, 0.025);  // on the trajectory, within the sensor jitter that smoothing removes

  // --hold 2: a stretch of at least 2 s with the wrist within 2 cm.
  int longest = 0;
  for (int f = 0; f < out.frames; ++f) {
    int g = f;
    while (g + 1 < out.frames && (wrist_at(g + 1) - wrist_at(f)).norm() <= 0.02) ++g;
    longest = std::max(longest, g - f);
  }
  EXPECT_GE(longest / fps, 2.0);

  // No joint moves between consecutive frames by more than 1.5 x the input's largest step.
  double largest = 0;
  for (int f = 1; f < out.frames; ++f) {
    for (int j = 0; j < out.joints; ++j) {
      largest = std::max(
          largest, (out.model[f * out.joints + j] - out.model[(f - 1) * out.joints + j]).norm());
    }
  }
  EXPECT_LE(largest, 1.5 * LargestInputStep());
  std::printf(
      "%s: amplitude reached %.3f of the init path; still hold %.2f s; largest step %.2fx the "
      "input's\n",
      GetParam().c_str(), travelled / along, longest / fps, largest / LargestInputStep());

  // --speed 2 halves init + return.
  auto fast = ParameterizedPlayer::Prepare(skeleton_, clip_, analysis_,
                                           {.amplitude = 0.8, .hold_s = 2.0, .speed = 2.0});
  ASSERT_TRUE(fast.ok());
  EXPECT_NEAR(fast->init_duration() + fast->return_duration(),
              (player->init_duration() + player->return_duration()) / 2, 1e-9);
  EXPECT_NEAR(fast->duration() - 2.0, (player->duration() - 2.0) / 2,
              1e-9);  // one repetition: no wait
}

INSTANTIATE_TEST_SUITE_P(
    SharedRecordings, RealExercisePlayback,
    ::testing::Values("uiprmd_m07_s01_e01_correct.csv", "uiprmd_m08_s01_e02_correct.csv",
                      "uiprmd_m09_s01_e01_correct.csv", "uiprmd_m10_s01_e01_correct.csv",
                      "irds_215_shoulder-abduction-left_05_correct.csv",
                      "irds_215_shoulder-flexion-right_02_correct.csv",
                      "irds_215_shoulder-forward-elevation_03_correct.csv"),
    [](const auto& param_info) {
      std::string name = param_info.param.substr(0, param_info.param.size() - 4);
      std::replace_if(
          name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
      return name;
    });

}  // namespace
}  // namespace vt::motion
