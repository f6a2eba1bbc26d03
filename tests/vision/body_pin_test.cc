// Pinning a posed body onto the joints it was posed from: on a real recording of another person
// the posed elbows, wrists, knees and ankles land on the recorded ones (they do not
// before pinning), the hand's skin follows the wrist, stretches stay inside their limits, and a
// frame without those joints leaves the pose as it was.
#include "vision/body_pin.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "shared_body.h"
#include "test_support.h"
#include "vision/body_pose.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;
namespace kinect = motion::kinect;

const HumanBody& Body() { return test::SharedBody("female_average_lowpoly"); }

constexpr int kPinned[] = {kinect::kElbowLeft,  kinect::kWristLeft, kinect::kElbowRight,
                           kinect::kWristRight, kinect::kKneeLeft,  kinect::kAnkleLeft,
                           kinect::kKneeRight,  kinect::kAnkleRight};

// The largest distance between a pinned joint of the frame and the posed body's.
double WorstPinnedError(const KinectFrame& frame, const KinectFrame& posed) {
  double worst = 0.0;
  for (int k : kPinned) {
    const auto& want = frame[static_cast<size_t>(k)];
    const auto& got = posed[static_cast<size_t>(k)];
    if (want && got) worst = std::max(worst, (*want - *got).norm());
  }
  return worst;
}

// KIMORE's subject (a man, standing) posing the female average body: its arms are shorter and
// its trunk is not his, so the posed joints miss his; pinned, they meet them.
TEST(BodyPin, PinnedJointsMeetARealRecordingOfAnotherPerson) {
  const HumanBody& body = Body();
  auto stream = motion::ReadSkeletonStreamCsvFile(vt::test::SharedDataDir() + "/kimore_es1_p1.csv");
  ASSERT_TRUE(stream) << stream.error().Message();
  BodyPoser poser(body);
  double worst_before = 0.0, worst_after = 0.0;
  int frames = 0;
  for (int f = 0; f < stream->frame_count(); f += 5) {
    const KinectFrame frame = KinectFrameOf(*stream, f);
    const BodyPose pose = poser.Pose(frame);
    auto skinning = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
    worst_before =
        std::max(worst_before, WorstPinnedError(frame, PosedKinectJoints(body, skinning)));
    PinToJoints(body, frame, &skinning);
    worst_after = std::max(worst_after, WorstPinnedError(frame, PosedKinectJoints(body, skinning)));
    ++frames;
  }
  ASSERT_GT(frames, 50);
  EXPECT_GT(worst_before, 0.04) << "the body alone should miss the recorded joints";
  EXPECT_LT(worst_after, 0.002);
}

// A forearm 30 % longer than the body's: the wrist is reached by stretching the forearm, and the
// hand's vertices move with it (they are carried, not left at the old wrist).
TEST(BodyPin, TheHandFollowsAStretchedForearm) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  KinectFrame frame;
  for (int k = 0; k < 25; ++k) {
    frame[static_cast<size_t>(k)] = KinectBindPoint(body, k);
  }
  const Vector3d elbow = *frame[kinect::kElbowLeft];
  const Vector3d wrist = *frame[kinect::kWristLeft];
  frame[kinect::kWristLeft] = elbow + 1.3 * (wrist - elbow);
  const BodyPose pose = poser.Pose(frame);
  auto skinning = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
  std::vector<Eigen::Vector3f> before, after;
  SkinVertices(body, skinning, &before);
  PinToJoints(body, frame, &skinning);
  SkinVertices(body, skinning, &after);
  EXPECT_LT(
      (*PosedKinectJoints(body, skinning)[kinect::kWristLeft] - *frame[kinect::kWristLeft]).norm(),
      0.002);
  const int hand = body.JointIndex("hand_l");
  ASSERT_GE(hand, 0);
  const Vector3d shift = *frame[kinect::kWristLeft] - wrist;
  int hand_vertices = 0;
  for (size_t v = 0; v < body.positions.size(); ++v) {
    if (body.influence_joints[v][0] != hand || body.influence_weights[v][0] < 0.99f) continue;
    ++hand_vertices;
    EXPECT_LT(((after[v] - before[v]).cast<double>() - shift).norm(), 0.01) << "vertex " << v;
  }
  EXPECT_GT(hand_vertices, 10);
}

// A swapped joint two metres away is reached only as far as the stretch limit allows.
TEST(BodyPin, StretchesStayInsideTheirLimits) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  KinectFrame frame;
  for (int k = 0; k < 25; ++k) frame[static_cast<size_t>(k)] = KinectBindPoint(body, k);
  const Vector3d elbow = *frame[kinect::kElbowRight];
  const double forearm = (*frame[kinect::kWristRight] - elbow).norm();
  frame[kinect::kWristRight] = elbow + Vector3d(-2.0, 0.0, 0.0);
  const BodyPose pose = poser.Pose(frame);
  auto skinning = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
  PinLimits limits;
  PinToJoints(body, frame, &skinning, limits);
  const KinectFrame posed = PosedKinectJoints(body, skinning);
  const double reached = (*posed[kinect::kWristRight] - *posed[kinect::kElbowRight]).norm();
  EXPECT_NEAR(reached, limits.max_stretch * forearm, 0.01 * forearm);
}

TEST(BodyPin, AFrameWithoutLimbsLeavesThePoseAlone) {
  const HumanBody& body = Body();
  BodyPoser poser(body);
  KinectFrame frame;
  frame[kinect::kSpineBase] = Vector3d(0.1, 0.9, 2.0);
  const BodyPose pose = poser.Pose(frame);
  const auto posed = SkinningTransforms(body, pose.local_rotations, pose.root_translation);
  auto pinned = posed;
  PinToJoints(body, frame, &pinned);
  for (size_t j = 0; j < posed.size(); ++j) {
    EXPECT_TRUE(posed[j].isApprox(pinned[j], 1e-6f)) << body.joints[j].name;
  }
}

}  // namespace
}  // namespace vt::vision
