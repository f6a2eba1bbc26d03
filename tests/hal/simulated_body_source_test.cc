#include "hal/simulated_body_source.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "motion/body_points.h"
#include "test_support.h"

namespace vt::hal {
namespace {

std::shared_ptr<const motion::PreparedExercise> Exercise() {
  auto e = motion::PreparedExercise::Load(
      vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv", 0);
  if (!e) ADD_FAILURE() << e.error().Message();
  return e ? *e : nullptr;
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
  const double rest_y =
      points.Extract(frame.positions, frame.tracked).at(motion::BodyPoint::kWristRight).y();
  ASSERT_TRUE((*source)->Observe({0, 1.0, {0.9, 2.0, 3.0, 1.0, 1}, nullptr}).ok());
  double highest = rest_y;
  for (double t = 1.0; t < 5.0; t += 1.0 / 30) {
    if ((*source)->Poll(t, &frame) != SourceStatus::kNewFrame) continue;
    highest = std::max(
        highest,
        points.Extract(frame.positions, frame.tracked).at(motion::BodyPoint::kWristRight).y());
  }
  EXPECT_GT(highest - rest_y, 0.6);  // abduction to ~140°: the wrist rises most of a metre
}

TEST(SimulatedBodySource, RefusesAnUnplayableExerciseOrProfile) {
  motion::PatientProfile bad;
  bad.speed_fraction = 0;
  EXPECT_FALSE(SimulatedBodySource::Create(Exercise(), bad).ok());
  EXPECT_FALSE(SimulatedBodySource::Create(nullptr, {}).ok());
}

std::shared_ptr<const motion::PreparedExercise> Prepared(const std::string& file) {
  auto e = motion::PreparedExercise::Load(vt::test::ConfigDir() + "/exercises/" + file, 0);
  if (!e) ADD_FAILURE() << e.error().Message();
  return e ? *e : nullptr;
}

// How far sideways (sensor x) and how far forward or back (sensor z) the right wrist goes from
// where it starts during 12 s after a cue showing `shown` (null: the exercise the source was made
// with, an abduction).
Eigen::Vector2d WristReachM(std::shared_ptr<const motion::PreparedExercise> shown) {
  auto source = SimulatedBodySource::Create(Exercise(), {});
  EXPECT_TRUE(source.ok());
  if (!source) return Eigen::Vector2d::Zero();
  EXPECT_TRUE((*source)->Observe({0, 1.0, {1.0, 1.0, 1.0, 1.0, 1}, std::move(shown)}).ok());
  // Read after the cue: another exercise may carry other joints.
  const motion::StreamBodyPoints points((*source)->joint_names());
  BodyFrame frame;
  std::optional<Eigen::Vector3d> start;
  Eigen::Vector2d reach = Eigen::Vector2d::Zero();
  for (double t = 1.0; t < 13.0; t += 1.0 / 30) {
    if ((*source)->Poll(t, &frame) != SourceStatus::kNewFrame) continue;
    const Eigen::Vector3d wrist =
        points.Extract(frame.positions, frame.tracked).at(motion::BodyPoint::kWristRight);
    if (!start) start = wrist;
    reach.x() = std::max(reach.x(), std::abs(wrist.x() - start->x()));
    reach.y() = std::max(reach.y(), std::abs(wrist.z() - start->z()));
  }
  return reach;
}

TEST(SimulatedBodySource, CopiesTheExerciseTheCueShows) {
  // The abduction it was made with takes the wrist far out to the side; told that the therapist
  // now shows an extension (the arm goes back), the patient copies that instead.
  const Eigen::Vector2d abduction = WristReachM(nullptr);
  const Eigen::Vector2d extension = WristReachM(Prepared("shoulder-extension-right/motion.bvh"));
  // Abduction: mostly sideways; extension: mostly back.
  EXPECT_GT(abduction.x(), abduction.y()) << abduction.transpose();
  EXPECT_GT(extension.y(), extension.x()) << extension.transpose();
  RecordProperty("abduction_reach_m",
                 std::to_string(abduction.x()) + " " + std::to_string(abduction.y()));
  RecordProperty("extension_reach_m",
                 std::to_string(extension.x()) + " " + std::to_string(extension.y()));
}

}  // namespace
}  // namespace vt::hal
