#include "motion/forward_kinematics.h"

#include <gtest/gtest.h>

#include "arm_fixture.h"
#include "test_support.h"

namespace vt::motion {
namespace {

using test::AboutZ;

Skeleton Arm() { return test::ArmSkeleton(); }

TEST(LocalToModel, RestPoseAddsOffsets) {
  const Skeleton arm = Arm();
  LocalPose local;
  local.Resize(3);
  for (int j = 0; j < 3; ++j) local.translations[j] = arm.rest_offset(j);
  ModelPose model;
  LocalToModel(arm, local, &model);
  EXPECT_TRUE(test::Near(model.positions[2], {0.55, 0, 0}, 1e-12));
}

TEST(LocalToModel, ChildInheritsParentRotation) {
  const Skeleton arm = Arm();
  LocalPose local;
  local.Resize(3);
  for (int j = 0; j < 3; ++j) local.translations[j] = arm.rest_offset(j);
  local.translations[0] = {1, 2, 3};
  local.rotations[0] = AboutZ(90);  // upper arm points up
  local.rotations[1] = AboutZ(90);  // elbow bent 90 degrees further
  ModelPose model;
  LocalToModel(arm, local, &model);
  EXPECT_TRUE(test::Near(model.positions[1], {1, 2.3, 3}, 1e-12));
  EXPECT_TRUE(test::Near(model.positions[2], {0.75, 2.3, 3}, 1e-12));
  EXPECT_TRUE(test::Near(model.orientations[2], AboutZ(180), 1e-12));
}

TEST(Clip, SampleInterpolatesBetweenFrames) {
  const Skeleton arm = Arm();
  Clip clip(arm, 10.0, 3);
  clip.rotation(1, 0) = AboutZ(90);
  clip.rotation(2, 0) = AboutZ(90);
  clip.translation(1, 0) = {1, 0, 0};
  EXPECT_DOUBLE_EQ(clip.duration(), 0.2);
  LocalPose pose;
  clip.Sample(0.05, &pose);
  EXPECT_TRUE(test::Near(pose.rotations[0], AboutZ(45), 1e-12));
  EXPECT_TRUE(test::Near(pose.translations[0], {0.5, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near(pose.translations[1], {0.3, 0, 0}, 1e-12));
  clip.Sample(-1.0, &pose);  // clamped to the first frame
  EXPECT_TRUE(test::Near(pose.rotations[0], Eigen::Quaterniond::Identity(), 1e-12));
  clip.Sample(5.0, &pose);  // clamped to the last frame
  EXPECT_TRUE(test::Near(pose.rotations[0], AboutZ(90), 1e-12));
}

TEST(Clip, SliceKeepsTheRequestedFrames) {
  const Skeleton arm = Arm();
  Clip clip(arm, 30.0, 10);
  for (int f = 0; f < 10; ++f) clip.translation(f, 0) = {static_cast<double>(f), 0, 0};
  const Clip slice = clip.Slice(3, 5);
  ASSERT_EQ(slice.frame_count(), 3);
  EXPECT_EQ(slice.translation(0, 0).x(), 3);
  EXPECT_EQ(slice.translation(2, 0).x(), 5);
}

TEST(ClipModelPositions, MatchesPerFrameForwardKinematics) {
  const Skeleton arm = Arm();
  Clip clip(arm, 30.0, 2);
  clip.rotation(1, 1) = AboutZ(90);
  const auto positions = ClipModelPositions(arm, clip);
  ASSERT_EQ(positions.size(), 6u);
  EXPECT_TRUE(test::Near(positions[2], {0.55, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near(positions[5], {0.3, 0.25, 0}, 1e-12));
}

}  // namespace
}  // namespace vt::motion
