#include "motion/repetition_counter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "motion/body_relative.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::motion {
namespace {

constexpr double kFps = 30.0;

// Levels 0 (rest) and 1 (top): mid 0.5, band +/- 0.1 at the default hysteresis.
RepetitionCounterOptions UnitLevels(int smoothing_window = 5) {
  RepetitionCounterOptions options;
  options.rest_level = 0.0;
  options.top_level = 1.0;
  options.smoothing_window = smoothing_window;
  return options;
}

// `repetitions` raised-cosine repetitions from rest 0 to top 1, `period_s` each, sampled at
// 30 Hz, with 1 s of rest before and after and uniform noise of +/- `noise` (fixed seed).
std::vector<double> NoisyRepetitions(int repetitions, double period_s, double noise,
                                     unsigned seed = 7) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  const double duration_s = 2.0 + repetitions * period_s;
  std::vector<double> signal;
  for (int frame = 0; frame / kFps < duration_s; ++frame) {
    const double t = frame / kFps - 1.0;
    const bool moving = t > 0.0 && t < repetitions * period_s;
    const double clean = moving ? 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * t / period_s) : 0.0;
    signal.push_back(clean + jitter(generator));
  }
  return signal;
}

// Feeds `signal` at 30 Hz.
RepetitionCounter CountOver(const std::vector<double>& signal,
                            const RepetitionCounterOptions& options) {
  RepetitionCounter counter(options);
  for (size_t i = 0; i < signal.size(); ++i) counter.Add(static_cast<double>(i) / kFps, signal[i]);
  return counter;
}

TEST(RepetitionCounter, StartsAtRestWithNoRepetitions) {
  const RepetitionCounter counter(UnitLevels());
  EXPECT_EQ(counter.repetitions(), 0);
  EXPECT_EQ(counter.phase(), RepetitionPhase::kRest);
  EXPECT_EQ(counter.last_repetition_time_s(), 0.0);
}

TEST(RepetitionCounter, EqualLevelsNeverCount) {
  RepetitionCounterOptions options;
  options.rest_level = options.top_level = 0.3;
  EXPECT_EQ(CountOver(NoisyRepetitions(3, 2.0, 0.05), options).repetitions(), 0);
}

TEST(RepetitionCounter, CountsNoisySinesExactly) {
  for (const int repetitions : {1, 2, 5, 9}) {
    for (const double period_s : {1.0, 2.5}) {
      for (const unsigned seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(testing::Message()
                     << repetitions << " repetitions of " << period_s << " s, seed " << seed);
        const RepetitionCounter counter =
            CountOver(NoisyRepetitions(repetitions, period_s, 0.15, seed), UnitLevels());
        EXPECT_EQ(counter.repetitions(), repetitions);
        EXPECT_EQ(counter.phase(), RepetitionPhase::kRest);
      }
    }
  }
}

TEST(RepetitionCounter, CountsOnTheRise) {
  // One repetition of 2 s after 1 s of rest, no noise, no smoothing: the signal crosses
  // mid + band = 0.6 on the way up, at t = 1 + 2 acos(-0.2) / (2 pi), well before the top.
  const RepetitionCounter counter = CountOver(NoisyRepetitions(1, 2.0, 0.0), UnitLevels(1));
  ASSERT_EQ(counter.repetitions(), 1);
  const double crossing_s = 1.0 + 2.0 * std::acos(-0.2) / (2.0 * std::numbers::pi);
  EXPECT_GE(counter.last_repetition_time_s(), crossing_s);
  EXPECT_LT(counter.last_repetition_time_s(), crossing_s + 1.0 / kFps + 1e-9);
  EXPECT_LT(counter.last_repetition_time_s(), 2.0);  // the top is at t = 2 s
}

TEST(RepetitionCounter, NoiseAroundMidNeverDoubleCounts) {
  // No smoothing, so the band alone has to hold: values alternate within mid +/- 0.09 (band 0.1).
  RepetitionCounter counter(UnitLevels(1));
  double t = 0.0;
  const auto add = [&](double value) {
    counter.Add(t, value);
    t += 1.0 / kFps;
  };
  add(0.0);
  for (int i = 0; i < 50; ++i) add(i % 2 == 0 ? 0.59 : 0.41);  // never crosses the top side
  EXPECT_EQ(counter.repetitions(), 0);
  add(0.61);
  EXPECT_EQ(counter.repetitions(), 1);
  for (int i = 0; i < 50; ++i) add(i % 2 == 0 ? 0.41 : 0.65);  // never back to the rest side
  EXPECT_EQ(counter.repetitions(), 1);
  add(0.39);
  add(0.61);
  EXPECT_EQ(counter.repetitions(), 2);
}

TEST(RepetitionCounter, NoisyHoldAtTopCountsOnce) {
  // Smoothed: a rise, then a long hold at mid with noise as large as the band.
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  std::vector<double> signal(30, 0.0);
  for (int i = 0; i < 15; ++i) signal.push_back(0.8);
  for (int i = 0; i < 300; ++i) signal.push_back(0.5 + jitter(generator));
  EXPECT_EQ(CountOver(signal, UnitLevels()).repetitions(), 1);
}

TEST(RepetitionCounter, PhasesFollowTheBand) {
  RepetitionCounter counter(UnitLevels(1));
  struct Step {
    double value;
    RepetitionPhase phase;
    int repetitions;
  };
  const std::vector<Step> steps = {
      {0.0, RepetitionPhase::kRest, 0},     {0.45, RepetitionPhase::kRising, 0},
      {0.65, RepetitionPhase::kTop, 1},     {0.95, RepetitionPhase::kTop, 1},
      {0.5, RepetitionPhase::kFalling, 1},  {0.62, RepetitionPhase::kTop, 1},
      {0.45, RepetitionPhase::kFalling, 1}, {0.35, RepetitionPhase::kRest, 1},
      {0.55, RepetitionPhase::kRising, 1},  {0.38, RepetitionPhase::kRest, 1},
      {0.45, RepetitionPhase::kRising, 1},  {0.7, RepetitionPhase::kTop, 2},
  };
  for (size_t i = 0; i < steps.size(); ++i) {
    counter.Add(static_cast<double>(i), steps[i].value);
    EXPECT_EQ(counter.phase(), steps[i].phase) << "step " << i;
    EXPECT_EQ(counter.repetitions(), steps[i].repetitions) << "step " << i;
  }
  EXPECT_EQ(counter.last_repetition_time_s(), 11.0);
}

TEST(RepetitionCounter, FirstSampleSetsThePhase) {
  // shared/data/README.md: armed ("below") when the first value is below mid.
  const auto first_phase = [](double value) {
    RepetitionCounter counter(UnitLevels(1));
    counter.Add(0.0, value);
    return counter.phase();
  };
  EXPECT_EQ(first_phase(0.2), RepetitionPhase::kRest);
  EXPECT_EQ(first_phase(0.45), RepetitionPhase::kRising);
  EXPECT_EQ(first_phase(0.55), RepetitionPhase::kFalling);
  EXPECT_EQ(first_phase(0.9), RepetitionPhase::kTop);

  // Starting at the top is not a repetition; the return to rest arms the next one.
  RepetitionCounter counter(UnitLevels(1));
  counter.Add(0.0, 0.9);
  counter.Add(0.1, 0.95);
  EXPECT_EQ(counter.repetitions(), 0);
  counter.Add(0.2, 0.1);
  counter.Add(0.3, 0.9);
  EXPECT_EQ(counter.repetitions(), 1);
}

TEST(RepetitionCounter, FallingSignalCountsWhenTopIsBelowRest) {
  std::vector<double> signal = NoisyRepetitions(4, 2.0, 0.1);
  for (double& value : signal) value = 2.0 - value;  // rest at 2, top at 1
  RepetitionCounterOptions options;
  options.rest_level = 2.0;
  options.top_level = 1.0;
  EXPECT_EQ(CountOver(signal, options).repetitions(), 4);
}

TEST(RepetitionCounter, IgnoresNonFiniteSamples) {
  std::vector<double> signal = NoisyRepetitions(3, 2.0, 0.05);
  for (size_t i = 0; i < signal.size(); i += 7)
    signal[i] = std::numeric_limits<double>::quiet_NaN();
  signal[3] = std::numeric_limits<double>::infinity();
  const RepetitionCounter counter = CountOver(signal, UnitLevels());
  EXPECT_EQ(counter.repetitions(), 3);
  EXPECT_TRUE(std::isfinite(counter.smoothed()));
}

TEST(RepetitionCounterLevels, EmptySignalGivesEqualLevels) {
  const RepetitionCounterOptions options = LevelsFromSignal({});
  EXPECT_EQ(options.rest_level, 0.0);
  EXPECT_EQ(options.top_level, 0.0);
}

TEST(RepetitionCounterLevels, MinAndMaxOfTheSmoothedSignal) {
  // A single-sample spike of 1 is averaged over the window of 5: the top level is 0.2.
  const std::vector<double> signal = {0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  const RepetitionCounterOptions smoothed = LevelsFromSignal(signal);
  EXPECT_DOUBLE_EQ(smoothed.rest_level, 0.0);
  EXPECT_DOUBLE_EQ(smoothed.top_level, 0.2);
  EXPECT_EQ(smoothed.smoothing_window, 5);
  const RepetitionCounterOptions raw = LevelsFromSignal(signal, 1);
  EXPECT_DOUBLE_EQ(raw.top_level, 1.0);
  EXPECT_EQ(raw.smoothing_window, 1);
  // Non-finite samples are skipped.
  const std::vector<double> with_nan = {std::numeric_limits<double>::quiet_NaN(), -2.0, 3.0};
  const RepetitionCounterOptions skipped = LevelsFromSignal(with_nan, 1);
  EXPECT_EQ(skipped.rest_level, -2.0);
  EXPECT_EQ(skipped.top_level, 3.0);
}

TEST(RepetitionCounterLevels, LevelsOfNoisySinesCountThem) {
  const std::vector<double> signal = NoisyRepetitions(6, 1.5, 0.1);
  EXPECT_EQ(CountOver(signal, LevelsFromSignal(signal)).repetitions(), 6);
}

// shared/data/labels.csv: kimore_es1_p1.csv (Es1, lifting of the arms) has reps = 4.
constexpr int kKimoreEs1P1Repetitions = 4;

SkeletonStream ReadKimoreEs1P1() {
  Result<SkeletonStream> stream = ReadSkeletonStreamCsvFile(test::SharedData("kimore_es1_p1.csv"));
  if (!stream) ADD_FAILURE() << stream.error().Message();
  return stream ? std::move(stream).value() : SkeletonStream{};
}

// Counts the repetitions of `signal` (one value per frame of `stream`) with levels from it.
int CountRecording(const SkeletonStream& stream, const std::vector<double>& signal) {
  RepetitionCounter counter(LevelsFromSignal(signal));
  for (int frame = 0; frame < stream.frame_count(); ++frame) {
    counter.Add(stream.times[static_cast<size_t>(frame)], signal[static_cast<size_t>(frame)]);
  }
  return counter.repetitions();
}

TEST(RepetitionCounter, CountsKimoreLiftingOfTheArmsFromMeanWristHeight) {
  const SkeletonStream stream = ReadKimoreEs1P1();
  ASSERT_GT(stream.frame_count(), 0);
  const int wrist_left = stream.JointIndex("WristLeft");
  const int wrist_right = stream.JointIndex("WristRight");
  ASSERT_GE(wrist_left, 0);
  ASSERT_GE(wrist_right, 0);
  // h(t) = mean of WristLeft.y and WristRight.y (shared/data/README.md, `reps`), metres.
  std::vector<double> height;
  for (int frame = 0; frame < stream.frame_count(); ++frame) {
    const bool tracked =
        stream.is_tracked(frame, wrist_left) && stream.is_tracked(frame, wrist_right);
    height.push_back(tracked ? 0.5 * (stream.position(frame, wrist_left).y() +
                                      stream.position(frame, wrist_right).y())
                             : std::numeric_limits<double>::quiet_NaN());
  }
  EXPECT_EQ(CountRecording(stream, height), kKimoreEs1P1Repetitions);
}

TEST(RepetitionCounter, CountsKimoreLiftingOfTheArmsBodyRelative) {
  const SkeletonStream stream = ReadKimoreEs1P1();
  ASSERT_GT(stream.frame_count(), 0);
  const int shoulder_left = stream.JointIndex("ShoulderLeft");
  const int wrist_left = stream.JointIndex("WristLeft");
  const int shoulder_right = stream.JointIndex("ShoulderRight");
  const int wrist_right = stream.JointIndex("WristRight");
  // Mean of each wrist's height above its shoulder, in body axes, in arm lengths.
  std::vector<double> height;
  int frames_with_axes = 0;
  for (int frame = 0; frame < stream.frame_count(); ++frame) {
    const std::optional<BodyAxes> axes = BodyAxesFromStreamFrame(stream, frame);
    if (!axes) {
      height.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    ++frames_with_axes;
    const Eigen::Vector3d left = ToBodyRelative(*axes, stream.position(frame, wrist_left),
                                                stream.position(frame, shoulder_left));
    const Eigen::Vector3d right = ToBodyRelative(*axes, stream.position(frame, wrist_right),
                                                 stream.position(frame, shoulder_right));
    height.push_back(0.5 * (left.y() + right.y()));
  }
  EXPECT_EQ(frames_with_axes, stream.frame_count());
  const RepetitionCounterOptions levels = LevelsFromSignal(height);
  // Arms from hanging (about one arm length below the shoulder) to raised well above it.
  EXPECT_LT(levels.rest_level, -0.7);
  EXPECT_GT(levels.top_level, 0.3);
  EXPECT_EQ(CountRecording(stream, height), kKimoreEs1P1Repetitions);
}

}  // namespace
}  // namespace vt::motion
