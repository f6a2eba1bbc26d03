#include "hal/simulated_body_source.h"

#include <gtest/gtest.h>

#include <memory>

#include "motion/body_points.h"
#include "test_support.h"

namespace vt::hal {
namespace {

const motion::Exercise& Exercise() {
  static const std::unique_ptr<motion::Exercise> exercise = [] {
    auto e = motion::LoadExercise(vt::test::ConfigDir() +
                                  "/exercises/shoulder-abduction-right/demonstration.csv");
    if (!e) ADD_FAILURE() << e.error().Message();
    return std::make_unique<motion::Exercise>(std::move(*e));
  }();
  return *exercise;
}

TEST(SimulatedBodySource, DeliversKinectFramesAtThirtyHertzOfTheCallersClock) {
  auto source = SimulatedBodySource::Create(Exercise(), {});
  ASSERT_TRUE(source.ok()) << source.error().Message();
  EXPECT_EQ((*source)->Describe(), "simulated patient 'healthy'");
  const auto& names = (*source)->joint_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "WristRight"), names.end());
  BodyFrame frame;
  int frames = 0;
  for (int tick = 0; tick <= 120; ++tick) {  // 1 s at 120 Hz, starting at 100 s
    if ((*source)->Poll(100.0 + tick / 120.0, &frame) == SourceStatus::kNewFrame) ++frames;
  }
  EXPECT_EQ(frames, 31);  // frames at 0, 1/30, ... 30/30 s
  EXPECT_EQ(frame.positions.size(), names.size());
  EXPECT_NEAR(frame.time_s, 101.0, 1e-9);
  EXPECT_EQ((*source)->Poll(101.0, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ((*source)->Poll(101.1, nullptr), SourceStatus::kNoNewFrame);
}

TEST(SimulatedBodySource, RaisesTheArmWhenTheTherapistStartsARepetition) {
  auto source = SimulatedBodySource::Create(Exercise(), {});
  ASSERT_TRUE(source.ok());
  const motion::StreamBodyPoints points((*source)->joint_names());
  BodyFrame frame;
  ASSERT_EQ((*source)->Poll(0.0, &frame), SourceStatus::kNewFrame);
  const double rest_y = points.Extract(frame.positions, frame.tracked)
                            .at(motion::BodyPoint::kWristRight)
                            .y();
  ASSERT_TRUE((*source)->ShowRepetition(0, 1.0, {0.9, 2.0, 3.0, 1.0, 1}).ok());
  double highest = rest_y;
  for (double t = 1.0; t < 5.0; t += 1.0 / 30) {
    if ((*source)->Poll(t, &frame) != SourceStatus::kNewFrame) continue;
    highest = std::max(highest, points.Extract(frame.positions, frame.tracked)
                                    .at(motion::BodyPoint::kWristRight)
                                    .y());
  }
  EXPECT_GT(highest - rest_y, 0.6);  // abduction to ~140°: the wrist rises most of a metre
}

TEST(SimulatedBodySource, RefusesAnUnplayableExerciseOrProfile) {
  motion::PatientProfile bad;
  bad.speed_fraction = 0;
  EXPECT_FALSE(SimulatedBodySource::Create(Exercise(), bad).ok());
  motion::Exercise still = Exercise();
  still.analysis.parameterizable = false;
  EXPECT_FALSE(SimulatedBodySource::Create(still, {}).ok());
}

}  // namespace
}  // namespace vt::hal
