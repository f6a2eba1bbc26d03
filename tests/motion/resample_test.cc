#include "motion/resample.h"

#include <gtest/gtest.h>

#include "arm_fixture.h"
#include "motion/trajectory.h"
#include "test_support.h"

namespace vt::motion {
namespace {

using Eigen::Vector3d;

using test::AboutZ;

Skeleton Arm() { return test::ArmSkeleton(); }

TEST(ResampleAtTimes, MakesIrregularFramesEvenlySpaced) {
  const Skeleton arm = Arm();
  Clip clip(arm, 30.0, 3);
  clip.translation(0, 0) = {0, 0, 0};
  clip.translation(1, 0) = {1, 0, 0};
  clip.translation(2, 0) = {3, 0, 0};
  clip.rotation(2, 1) = AboutZ(90);
  // Frame 1 came late: at 0.1 s, frame 2 at 0.2 s.
  const std::vector<double> times = {0.0, 0.1, 0.2};
  const Clip out = ResampleAtTimes(clip, times, 20.0);
  ASSERT_EQ(out.frame_count(), 5);  // 0, 0.05, ..., 0.2
  EXPECT_DOUBLE_EQ(out.fps(), 20.0);
  EXPECT_TRUE(test::Near(out.translation(1, 0), {0.5, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near(out.translation(3, 0), {2, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near(out.rotation(3, 1), AboutZ(45), 1e-12));
  EXPECT_TRUE(test::Near(out.translation(4, 0), {3, 0, 0}, 1e-12));
}

TEST(Resample, ChangesRateOverTheSameDuration) {
  const Skeleton arm = Arm();
  Clip clip(arm, 10.0, 11);  // 1 s
  for (int f = 0; f < 11; ++f) clip.rotation(f, 1) = AboutZ(9.0 * f);
  const Clip out = Resample(clip, 30.0);
  ASSERT_EQ(out.frame_count(), 31);
  EXPECT_NEAR(out.duration(), 1.0, 1e-12);
  EXPECT_TRUE(test::Near(out.rotation(1, 1), AboutZ(3.0), 1e-9));
  EXPECT_TRUE(test::Near(out.rotation(30, 1), AboutZ(90.0), 1e-9));
}

TEST(JointTrajectory, ExpressesAJointInItsAncestorsFrame) {
  const Skeleton arm = Arm();
  Clip clip(arm, 30.0, 2);
  clip.translation(1, 0) = {5, 0, 0};  // the whole body moves
  clip.rotation(1, 0) = AboutZ(90);    // and turns
  const int wrist = arm.Find("Wrist"), shoulder = arm.Find("Shoulder");
  auto local = JointTrajectory(arm, clip, wrist, shoulder);
  ASSERT_TRUE(local.ok());
  // Relative to the shoulder the wrist does not move: a point constraint.
  EXPECT_TRUE(test::Near((*local)[0], {0.55, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near((*local)[1], {0.55, 0, 0}, 1e-12));
  auto model = JointTrajectory(arm, clip, wrist, kModelSpace);
  ASSERT_TRUE(model.ok());
  EXPECT_TRUE(test::Near((*model)[1], {5, 0.55, 0}, 1e-12));
}

TEST(JointTrajectory, RejectsAReferenceThatIsNotAnAncestor) {
  const Skeleton arm = Arm();
  Clip clip(arm, 30.0, 2);
  auto result = JointTrajectory(arm, clip, arm.Find("Elbow"), arm.Find("Wrist"));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().reason, "reference joint is not an ancestor of 'Elbow'");
  EXPECT_FALSE(JointTrajectory(arm, clip, 99, kModelSpace).ok());
}

}  // namespace
}  // namespace vt::motion
