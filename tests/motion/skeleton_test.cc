#include "motion/skeleton.h"

#include <gtest/gtest.h>

namespace vt::motion {
namespace {

RawSkeleton ArmSkeleton() {
  RawSkeleton raw;
  RawJoint& root = raw.roots.emplace_back();
  root.name = "Hips";
  RawJoint& spine = root.children.emplace_back();
  spine.name = "Spine";
  spine.offset = {0, 0.3, 0};
  RawJoint& arm = spine.children.emplace_back();
  arm.name = "LeftArm";
  arm.offset = {0.2, 0.1, 0};
  RawJoint& fore = arm.children.emplace_back();
  fore.name = "LeftForeArm";
  fore.offset = {0.3, 0, 0};
  RawJoint& leg = root.children.emplace_back();
  leg.name = "LeftUpLeg";
  leg.offset = {0.1, -0.1, 0};
  return raw;
}

TEST(BuildSkeleton, RejectsEmptySkeleton) {
  auto result = BuildSkeleton(RawSkeleton{});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().reason, "the skeleton has no joints");
}

TEST(BuildSkeleton, RejectsDuplicateNames) {
  RawSkeleton raw = ArmSkeleton();
  raw.roots[0].children[1].name = "Spine";
  auto result = BuildSkeleton(raw);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().reason, "joint name 'Spine' is used twice");
}

TEST(BuildSkeleton, RejectsEmptyNameAndNonFiniteOffset) {
  RawSkeleton raw = ArmSkeleton();
  raw.roots[0].children[0].children[0].name = "";
  EXPECT_FALSE(BuildSkeleton(raw).ok());
  raw = ArmSkeleton();
  raw.roots[0].children[0].offset.x() = std::numeric_limits<double>::quiet_NaN();
  auto result = BuildSkeleton(raw);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().reason, "joint 'Spine' has a non-finite offset");
}

TEST(BuildSkeleton, PacksJointsDepthFirstWithParentsFirst) {
  auto result = BuildSkeleton(ArmSkeleton());
  ASSERT_TRUE(result.ok()) << result.error().Message();
  const Skeleton& s = *result;
  ASSERT_EQ(s.joint_count(), 5);
  EXPECT_EQ(s.name(0), "Hips");
  EXPECT_EQ(s.name(1), "Spine");
  EXPECT_EQ(s.name(2), "LeftArm");
  EXPECT_EQ(s.name(3), "LeftForeArm");
  EXPECT_EQ(s.name(4), "LeftUpLeg");
  EXPECT_EQ(s.parent(0), Skeleton::kNoParent);
  for (int j = 1; j < s.joint_count(); ++j) EXPECT_LT(s.parent(j), j);
  EXPECT_EQ(s.parent(4), 0);
  EXPECT_EQ(s.Find("LeftForeArm"), 3);
  EXPECT_EQ(s.Find("Nope"), -1);
  EXPECT_TRUE(s.IsAncestor(0, 3));
  EXPECT_TRUE(s.IsAncestor(1, 3));
  EXPECT_FALSE(s.IsAncestor(4, 3));
  EXPECT_FALSE(s.IsAncestor(3, 3));
  EXPECT_EQ(s.Children(0), (std::vector<int>{1, 4}));
  EXPECT_EQ(s.rest_offset(2), Eigen::Vector3d(0.2, 0.1, 0));
}

TEST(ToRawSkeleton, RoundTripsThroughBuild) {
  auto built = BuildSkeleton(ArmSkeleton());
  ASSERT_TRUE(built.ok());
  auto rebuilt = BuildSkeleton(ToRawSkeleton(*built));
  ASSERT_TRUE(rebuilt.ok());
  ASSERT_EQ(rebuilt->joint_count(), built->joint_count());
  for (int j = 0; j < built->joint_count(); ++j) {
    EXPECT_EQ(rebuilt->name(j), built->name(j));
    EXPECT_EQ(rebuilt->parent(j), built->parent(j));
    EXPECT_EQ(rebuilt->rest_offset(j), built->rest_offset(j));
  }
}

}  // namespace
}  // namespace vt::motion
