// The reported joints and the part proposals: a confident proposal nearby pulls its joint part of
// the way, one farther than kProposalDisputeM replaces it (with its own confidence), a weak or
// missing one leaves the fit as it is; the trunk is never moved.
#include "vision/reported_joints.h"

#include <gtest/gtest.h>

namespace vt::vision {
namespace {

JointProposal Proposal(const Eigen::Vector3d& at, double confidence) {
  return {true, at, confidence};
}

UpperBodyPose ArmsOut() {
  UpperBodyPose pose;
  for (size_t j = 0; j < pose.joints.size(); ++j) pose.joints[j] = Eigen::Vector3d(0, 0, 2);
  pose.joints[kUpperShoulderL] = {-0.17, 0.4, 2};
  pose.joints[kUpperElbowL] = {-0.42, 0.4, 2};
  pose.joints[kUpperWristL] = {-0.64, 0.4, 2};
  pose.joints[kUpperShoulderR] = {0.17, 0.4, 2};
  pose.joints[kUpperElbowR] = {0.42, 0.4, 2};
  pose.joints[kUpperWristR] = {0.64, 0.4, 2};
  return pose;
}

TEST(ReportedJoints, OnlyAConfidentProposalFartherThanThePullDisputes) {
  const Eigen::Vector3d joint(0, 0, 2);
  EXPECT_FALSE(ProposalDisputes(Proposal({0, 0.14, 2}, 0.9), joint));
  EXPECT_TRUE(ProposalDisputes(Proposal({0, 0.16, 2}, 0.9), joint));
  EXPECT_FALSE(ProposalDisputes(Proposal({0, 0.5, 2}, kMinProposalConfidence - 0.01), joint));
  JointProposal missing = Proposal({0, 0.5, 2}, 0.9);
  missing.found = false;
  EXPECT_FALSE(ProposalDisputes(missing, joint));
}

TEST(ReportedJoints, ANearProposalPullsItsJointPartOfTheWay) {
  UpperBodyPose pose = ArmsOut();
  JointProposals proposals{};
  proposals[kProposeElbowLeft] =
      Proposal(pose.joints[kUpperElbowL] + Eigen::Vector3d(0, 0.1, 0), 0.8);
  const UpperBodyPose before = pose;
  PullTowardProposals(proposals, 0.5, &pose);
  // 0.5 times confidence 0.8 of the 10 cm.
  EXPECT_NEAR((pose.joints[kUpperElbowL] - before.joints[kUpperElbowL]).y(), 0.04, 1e-12);
  for (size_t j = 0; j < pose.joints.size(); ++j) {
    if (j == kUpperElbowL) continue;
    EXPECT_EQ(pose.joints[j], before.joints[j]) << j;
  }
}

TEST(ReportedJoints, AFarProposalIsNotPulledTowardButReplacesItsJoint) {
  UpperBodyPose pose = ArmsOut();
  const UpperBodyPose before = pose;
  JointProposals proposals{};
  // The right wrist seen 30 cm above where the fit left it, the left elbow 5 cm off (pulled
  // only), the right elbow's proposal far but weak (ignored), and a head far off (not an arm).
  const Eigen::Vector3d seen_wrist = pose.joints[kUpperWristR] + Eigen::Vector3d(0, 0.3, 0);
  proposals[kProposeWristRight] = Proposal(seen_wrist, 0.7);
  proposals[kProposeElbowLeft] =
      Proposal(pose.joints[kUpperElbowL] + Eigen::Vector3d(0, 0.05, 0), 0.9);
  proposals[kProposeElbowRight] =
      Proposal(pose.joints[kUpperElbowR] + Eigen::Vector3d(0, 0.4, 0), 0.2);
  proposals[kProposeHead] = Proposal(pose.joints[kUpperHead] + Eigen::Vector3d(0, 0.5, 0), 1.0);

  PullTowardProposals(proposals, 0.5, &pose);
  EXPECT_EQ(pose.joints[kUpperWristR], before.joints[kUpperWristR]);  // too far to pull
  std::array<double, kUpperJointCount> confidence;
  confidence.fill(1.0);
  const UpperBodyPose pulled = pose;
  ReplaceDisputedJoints(proposals, &pose, &confidence);
  EXPECT_EQ(pose.joints[kUpperWristR], seen_wrist);
  EXPECT_DOUBLE_EQ(confidence[kUpperWristR], 0.7);
  for (size_t j = 0; j < pose.joints.size(); ++j) {
    if (j == kUpperWristR) continue;
    EXPECT_EQ(pose.joints[j], pulled.joints[j]) << j;
    EXPECT_DOUBLE_EQ(confidence[j], 1.0) << j;
  }
}

TEST(ReportedJoints, AProposalOutOfTheArmsReachDoesNotReplaceItsJoint) {
  UpperBodyPose pose = ArmsOut();
  const UpperBodyPose before = pose;
  JointProposals proposals{};
  // The left wrist "seen" 0.7 m from its shoulder (the arm is 0.47 m long: 1.2 times is 0.564 m),
  // the right one 0.5 m from its shoulder and 0.2 m from the fitted wrist (within reach).
  const Eigen::Vector3d right_seen = pose.joints[kUpperShoulderR] + Eigen::Vector3d(0.3, -0.4, 0);
  proposals[kProposeWristLeft] =
      Proposal(pose.joints[kUpperShoulderL] + Eigen::Vector3d(0, -0.7, 0), 0.9);
  proposals[kProposeWristRight] = Proposal(right_seen, 0.9);
  std::array<double, kUpperJointCount> confidence;
  confidence.fill(1.0);
  ReplaceDisputedJoints(proposals, &pose, &confidence);
  EXPECT_EQ(pose.joints[kUpperWristL], before.joints[kUpperWristL]);
  EXPECT_DOUBLE_EQ(confidence[kUpperWristL], 1.0);
  EXPECT_EQ(pose.joints[kUpperWristR], right_seen);
}

}  // namespace
}  // namespace vt::vision
