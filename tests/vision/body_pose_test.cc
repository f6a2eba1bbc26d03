// The body poser aims the skinned body's bones at recorded Kinect joints: the bind points give the
// bind pose back, a real recording's bone directions are reproduced, the pelvis sits on the
// recorded SpineBase, a straightening elbow keeps its twist, and streams without legs or joints
// give finite poses.
#include "vision/body_pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "shared_body.h"
#include "test_support.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;

using motion::kinect::kElbowLeft;
using motion::kinect::kElbowRight;
using motion::kinect::kHandLeft;
using motion::kinect::kShoulderLeft;
using motion::kinect::kShoulderRight;
using motion::kinect::kSpineBase;
using motion::kinect::kWristLeft;
using motion::kinect::kWristRight;

const HumanBody& Body() { return test::SharedBody("male_average_lowpoly"); }

KinectFrame BindFrame(const HumanBody& body) {
  KinectFrame frame;
  for (int k = 0; k < 25; ++k) {
    frame[static_cast<size_t>(k)] =
        body.kinect_bind_positions.at(std::string(motion::kKinectJointNames[k]));
  }
  return frame;
}

KinectFrame Posed(const HumanBody& body, const BodyPose& pose) {
  const auto skinning = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
  return PosedKinectJoints(body, skinning);
}

double AngleDeg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

Vector3d Direction(const KinectFrame& frame, int from, int to) {
  return (*frame[static_cast<size_t>(to)] - *frame[static_cast<size_t>(from)]).normalized();
}

TEST(BodyPose, TheBindPointsGiveTheBindPoseBack) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  const BodyPose pose = poser.Pose(BindFrame(body));
  const KinectFrame posed = Posed(body, pose);
  const KinectFrame bind = BindFrame(body);
  for (int k = 0; k < 25; ++k) {
    ASSERT_TRUE(posed[static_cast<size_t>(k)].has_value()) << motion::kKinectJointNames[k];
    EXPECT_TRUE(
        vt::test::Near(*posed[static_cast<size_t>(k)], *bind[static_cast<size_t>(k)], 0.002))
        << motion::kKinectJointNames[k];
  }
}

// Every frame of a real Kinect recording (KIMORE, a person other than the body): the posed
// upper arms and forearms point where the recording's do, and the pelvis sits on its SpineBase.
TEST(BodyPose, ReproducesTheBoneDirectionsOfARealRecording) {
  const HumanBody& body = Body();
  auto stream = motion::ReadSkeletonStreamCsvFile(vt::test::SharedDataDir() + "/kimore_es1_p1.csv");
  ASSERT_TRUE(stream) << stream.error().Message();
  BodyPoser poser(body);
  std::vector<double> errors;
  double worst_base_m = 0.0;
  for (int f = 0; f < stream->frame_count(); ++f) {
    const KinectFrame frame = KinectFrameOf(*stream, f);
    const KinectFrame posed = Posed(body, poser.Pose(frame));
    for (auto [from, to] : {std::pair{kShoulderLeft, kElbowLeft},
                            {kElbowLeft, kWristLeft},
                            {kShoulderRight, kElbowRight},
                            {kElbowRight, kWristRight}}) {
      if (!frame[static_cast<size_t>(from)] || !frame[static_cast<size_t>(to)]) continue;
      errors.push_back(AngleDeg(Direction(frame, from, to), Direction(posed, from, to)));
    }
    if (frame[kSpineBase]) {
      worst_base_m = std::max(worst_base_m, (*frame[kSpineBase] - *posed[kSpineBase]).norm());
    }
  }
  ASSERT_GT(errors.size(), 400u);
  std::sort(errors.begin(), errors.end());
  // Aimed bones reproduce the direction exactly; what is left comes from the clavicle limit
  // moving the shoulder the upper arm hangs from.
  EXPECT_LT(errors[errors.size() / 2], 2.0);
  EXPECT_LT(errors[errors.size() * 95 / 100], 6.0);
  EXPECT_LT(worst_base_m, 1e-3);
}

// An arm raised sideways with the elbow bent forward, then straightened: the upper arm's twist
// about its own axis stays where the bent frame put it instead of jumping to the bind's.
TEST(BodyPose, AStraighteningElbowKeepsItsTwist) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  KinectFrame frame = BindFrame(body);
  const Vector3d shoulder = *frame[kShoulderLeft];
  const Vector3d elbow = shoulder + Vector3d(0.28, 0.0, 0.0);  // Abducted to the horizontal.
  frame[kElbowLeft] = elbow;
  frame[kWristLeft] = elbow + Vector3d(0.0, 0.25, 0.0);  // Forearm pointing up: hinge along z.
  frame[kHandLeft] = std::nullopt;                       // No hand: the forearm decides.
  const BodyPose bent = poser.Pose(frame);
  const int upper = body.JointIndex("upperarm_l");
  ASSERT_GE(upper, 0);
  auto hinge_of = [&](const BodyPose& pose) {
    const auto skinning = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
    // The bone's own z axis (the bind's forward) after posing.
    return (skinning[static_cast<size_t>(upper)].linear() * Eigen::Vector3f::UnitZ())
        .cast<double>()
        .normalized();
  };
  const Vector3d bent_axis = hinge_of(bent);
  frame[kWristLeft] = elbow + Vector3d(0.25, 0.002, 0.0);  // Straight: no hinge to be seen.
  const Vector3d straight_axis = hinge_of(poser.Pose(frame));
  EXPECT_LT(AngleDeg(bent_axis, straight_axis), 3.0);
  // A fresh poser has no history and may twist otherwise; the test above must be able to fail.
  BodyPoser fresh(body);
  const KinectFrame straight_only = frame;
  const Vector3d fresh_axis = hinge_of(fresh.Pose(straight_only));
  EXPECT_GT(AngleDeg(bent_axis, fresh_axis), 20.0);
}

TEST(BodyPose, AStreamWithoutLegsOrJointsGivesAFinitePose) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  KinectFrame upper_only = BindFrame(body);
  for (int k : {0, 12, 13, 14, 15, 16, 17, 18, 19}) upper_only[static_cast<size_t>(k)].reset();
  for (const KinectFrame& frame : {upper_only, KinectFrame{}}) {
    const KinectFrame posed = Posed(body, poser.Pose(frame));
    for (const auto& joint : posed) {
      ASSERT_TRUE(joint.has_value());
      EXPECT_TRUE(joint->allFinite());
    }
  }
  // Without a pelvis the body hangs from the SpineShoulder.
  const KinectFrame posed = Posed(body, poser.Pose(upper_only));
  EXPECT_TRUE(vt::test::Near(*posed[20], *upper_only[20], 1e-3));
}

}  // namespace
}  // namespace vt::vision
