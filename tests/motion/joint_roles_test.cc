#include "motion/joint_roles.h"

#include <gtest/gtest.h>

#include <initializer_list>

namespace vt::motion {
namespace {

// A chain skeleton: each name the child of the one before, except names after "|", which hang
// from the first joint (for a second branch).
Skeleton Chain(std::initializer_list<const char*> names) {
  RawSkeleton raw;
  RawJoint* parent = nullptr;
  RawJoint* root = nullptr;
  for (const char* name : names) {
    if (std::string(name) == "|") {
      parent = root;
      continue;
    }
    RawJoint* joint =
        parent == nullptr ? &raw.roots.emplace_back() : &parent->children.emplace_back();
    joint->name = name;
    joint->offset = {0, 0.1, 0};
    if (root == nullptr) root = joint;
    parent = joint;
  }
  return BuildSkeleton(raw).value();
}

std::string RoleJoint(const Skeleton& s, const JointRoles& roles, JointRole role) {
  return roles.has(role) ? s.name(roles.joint(role)) : "-";
}

TEST(JointRoles, ResolvesKinectNames) {
  const Skeleton s = Chain({"SpineBase", "SpineMid", "SpineShoulder", "ShoulderLeft", "ElbowLeft",
                            "WristLeft", "HandLeft", "|", "HipRight", "KneeRight"});
  auto roles = ResolveJointRoles(s);
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kPelvis), "SpineBase");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kSpine), "SpineMid");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kChest), "SpineShoulder");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kShoulderLeft), "ShoulderLeft");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kWristLeft), "WristLeft");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kHandLeft), "HandLeft");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kKneeRight), "KneeRight");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kClavicleLeft), "-");
}

TEST(JointRoles, CmuLeftShoulderIsTheCollarAndLeftArmTheShoulder) {
  const Skeleton s = Chain({"Hips", "LowerBack", "Spine", "Spine1", "LeftShoulder", "LeftArm",
                            "LeftForeArm", "LeftHand", "LeftFingerBase", "LeftHandIndex1", "|",
                            "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"});
  auto roles = ResolveJointRoles(s);
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kPelvis), "Hips");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kSpine), "Spine");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kChest), "Spine1");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kClavicleLeft), "LeftShoulder");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kShoulderLeft), "LeftArm");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kElbowLeft), "LeftForeArm");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kWristLeft), "LeftHand");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kHandLeft), "LeftHandIndex1");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kHipLeft), "LeftUpLeg");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kKneeLeft), "LeftLeg");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kAnkleLeft), "LeftFoot");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kFootLeft), "LeftToeBase");
}

TEST(JointRoles, WithoutCollarJointsLeftShoulderIsTheShoulder) {
  const Skeleton s = Chain({"Hips", "Chest", "RightShoulder", "RightElbow", "RightWrist"});
  auto roles = ResolveJointRoles(s);
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kShoulderRight), "RightShoulder");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kClavicleRight), "-");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kElbowRight), "RightElbow");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kWristRight), "RightWrist");
}

TEST(JointRoles, ResolvesBiovisionAndMixamoNames) {
  const Skeleton bio =
      Chain({"Hips", "Chest", "LeftCollar", "LeftUpArm", "LeftLowArm", "LeftHand"});
  auto roles = ResolveJointRoles(bio);
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(bio, *roles, JointRole::kClavicleLeft), "LeftCollar");
  EXPECT_EQ(RoleJoint(bio, *roles, JointRole::kShoulderLeft), "LeftUpArm");
  EXPECT_EQ(RoleJoint(bio, *roles, JointRole::kElbowLeft), "LeftLowArm");
  EXPECT_EQ(RoleJoint(bio, *roles, JointRole::kWristLeft), "LeftHand");

  const Skeleton mixamo =
      Chain({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2",
             "mixamorig:RightShoulder", "mixamorig:RightArm", "mixamorig:RightForeArm",
             "mixamorig:RightHand"});
  roles = ResolveJointRoles(mixamo);
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(mixamo, *roles, JointRole::kChest), "mixamorig:Spine2");
  EXPECT_EQ(RoleJoint(mixamo, *roles, JointRole::kShoulderRight), "mixamorig:RightArm");
  EXPECT_EQ(RoleJoint(mixamo, *roles, JointRole::kWristRight), "mixamorig:RightHand");
}

TEST(JointRoles, OverridesWinAndUnknownOverrideIsAnError) {
  const Skeleton s = Chain({"root", "torso", "arm_a", "arm_b", "arm_c"});
  auto roles = ResolveJointRoles(s, {{JointRole::kShoulderLeft, "arm_a"},
                                     {JointRole::kElbowLeft, "arm_b"},
                                     {JointRole::kWristLeft, "arm_c"}});
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kElbowLeft), "arm_b");
  EXPECT_EQ(RoleJoint(s, *roles, JointRole::kPelvis), "root");
  EXPECT_EQ(roles->RoleOf(s.Find("arm_c")), JointRole::kWristLeft);

  auto bad = ResolveJointRoles(s, {{JointRole::kWristRight, "hand"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().reason, "role WristRight: no joint named 'hand'");
}

TEST(JointRoles, NormalisesNames) {
  EXPECT_EQ(NormaliseJointName("mixamorig:Left_Fore-Arm"), "leftforearm");
  EXPECT_EQ(NormaliseJointName("Shoulder Left"), "shoulderleft");
  EXPECT_EQ(KinectNameForRole(JointRole::kShoulderRight), "ShoulderRight");
  EXPECT_FALSE(KinectNameForRole(JointRole::kClavicleLeft).has_value());
}

}  // namespace
}  // namespace vt::motion
