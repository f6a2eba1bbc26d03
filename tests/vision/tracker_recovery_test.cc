// The recovery events drawn into depth frames (vision/recovery_event.h) and how soon the tracker
// came back (vision/tracker_recovery.h).
#include "vision/tracker_recovery.h"

#include <gtest/gtest.h>

#include <vector>

#include "motion/kinect_joints.h"
#include "vision/depth_tracker.h"

namespace vt::vision {
namespace {

namespace kinect = motion::kinect;

TEST(RecoveryEvent, NamesRoundTrip) {
  for (RecoveryEvent event : {RecoveryEvent::kLeave, RecoveryEvent::kArmOccluded}) {
    EXPECT_EQ(RecoveryEventFromName(RecoveryEventName(event)), event);
  }
  EXPECT_FALSE(RecoveryEventFromName("vanish"));
}

TEST(RecoveryEvent, TheWindowIsOneSecondWithTheTrackerSettledBeforeAndMovingAfter) {
  const RecoveryWindow window = RecoveryWindowFor(150, 30.0);
  EXPECT_EQ(window.first, 40);  // a third of the 120 frames that are not the event
  EXPECT_EQ(window.end, 70);
  EXPECT_TRUE(window.Contains(40));
  EXPECT_FALSE(window.Contains(70));
  // A one-repetition recording (UI-PRMD, 63 frames) holds it, with half a second before.
  EXPECT_EQ(RecoveryWindowFor(63, 30.0).first, 15);
  // Half a second before and after at the least.
  EXPECT_EQ(RecoveryWindowFor(60, 30.0).first, 15);
  EXPECT_EQ(RecoveryWindowFor(59, 30.0).first, RecoveryWindowFor(59, 30.0).end);
}

TEST(RecoveryEvent, RemovePersonClearsThePersonAndItsEdgesOnly) {
  DepthIntrinsics intrinsics;
  IdealDepth ideal = IdealDepth::Empty(intrinsics);
  DepthImage image = DepthImage::Empty(intrinsics);
  for (auto& mm : image.depth_mm) mm = 3000;
  for (int v = 100; v < 140; ++v) {
    for (int u = 150; u < 170; ++u) ideal.label[ideal.index(u, v)] = SurfaceLabel::kPerson;
  }
  ideal.label[ideal.index(10, 10)] = SurfaceLabel::kBystander;
  RemovePerson(ideal, &image);
  EXPECT_EQ(image.at(160, 120), 0);
  EXPECT_EQ(image.at(148, 120), 0);     // two pixels of edge
  EXPECT_EQ(image.at(147, 120), 3000);  // not three
  EXPECT_EQ(image.at(10, 10), 3000);    // another person stays
}

KinectFrame ArmsDown(double z) {
  KinectFrame truth;
  truth[kinect::kShoulderRight] = Eigen::Vector3d(0.2, 0.45, z);
  truth[kinect::kElbowRight] = Eigen::Vector3d(0.22, 0.2, z);
  truth[kinect::kWristRight] = Eigen::Vector3d(0.24, -0.05, z - 0.1);
  truth[kinect::kHandRight] = Eigen::Vector3d(0.25, -0.12, z - 0.1);
  truth[kinect::kWristLeft] = Eigen::Vector3d(-0.24, -0.05, z);
  return truth;
}

TEST(RecoveryEvent, TheBoardHidesTheRightArmAndNotTheLeft) {
  for (const DepthIntrinsics intrinsics :
       {DepthIntrinsics{}, DepthIntrinsics{640, 480, 1.0210176, 0.7958701}}) {
    DepthImage image = DepthImage::Empty(intrinsics);
    for (auto& mm : image.depth_mm) mm = 2000;
    const KinectFrame truth = ArmsDown(2.0);
    OccludeRightArm(truth, &image);
    for (int joint : {kinect::kShoulderRight, kinect::kElbowRight, kinect::kWristRight}) {
      const Eigen::Vector2d pixel = intrinsics.Project(*truth[static_cast<size_t>(joint)]);
      // In front of the arm's nearest joint (1.9 m) by the gap.
      EXPECT_EQ(image.at(static_cast<int>(pixel.x()), static_cast<int>(pixel.y())),
                static_cast<uint16_t>(1000 * (1.9 - kOccluderGapM) + 0.5));
    }
    const Eigen::Vector2d left = intrinsics.Project(*truth[kinect::kWristLeft]);
    EXPECT_EQ(image.at(static_cast<int>(left.x()), static_cast<int>(left.y())), 2000);
  }
  // Without the arm in the truth nothing is drawn.
  DepthImage image = DepthImage::Empty(DepthIntrinsics{});
  OccludeRightArm(KinectFrame{}, &image);
  for (uint16_t mm : image.depth_mm) ASSERT_EQ(mm, 0);
}

// A stream of the tracker's joints, every arm joint at `offset` metres (per frame) from a fixed
// pose along x.
motion::SkeletonStream Stream(const std::vector<double>& offsets) {
  motion::SkeletonStream s;
  s.joint_names = DepthTracker::JointNames();
  for (size_t f = 0; f < offsets.size(); ++f) {
    std::vector<Eigen::Vector3d> positions(s.joint_names.size());
    for (size_t j = 0; j < positions.size(); ++j) {
      positions[j] = Eigen::Vector3d(0.1 * static_cast<double>(j) + offsets[f], 0.0, 2.0);
    }
    s.AppendFrame(static_cast<double>(f) / 30.0, positions,
                  std::vector<uint8_t>(positions.size(), 1));
  }
  return s;
}

TEST(TrackerRecovery, CountsTheFramesUntilTheArmsAreBackWithinFiveCentimetres) {
  const RecoveryWindow window{10, 20};
  std::vector<double> truth(40, 0.0), tracked(40, 0.02), undisturbed(40, 0.02);
  for (int f = 10; f < 22; ++f) tracked[static_cast<size_t>(f)] = 0.3;  // two frames late
  auto result = MeasureRecovery(Stream(truth), Stream(tracked), Stream(undisturbed), window);
  ASSERT_TRUE(result) << result.error().Message();
  EXPECT_TRUE(result->settled_before);
  EXPECT_EQ(result->frames_to_truth, 3);
  EXPECT_EQ(result->frames_to_undisturbed, 3);
  EXPECT_TRUE(result->RecoveredFromTruth());

  for (int f = 20; f < 40; ++f) tracked[static_cast<size_t>(f)] = 0.3;  // never back
  result = MeasureRecovery(Stream(truth), Stream(tracked), Stream(undisturbed), window);
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->frames_to_truth);
  EXPECT_FALSE(result->RecoveredFromTruth());
}

TEST(TrackerRecovery, AnInaccurateTrackerComesBackToItsOwnRunButNotToTheTruth) {
  const RecoveryWindow window{10, 20};
  std::vector<double> truth(40, 0.0), tracked(40, 0.08), undisturbed(40, 0.08);
  for (int f = 10; f < 20; ++f) tracked[static_cast<size_t>(f)] = 0.5;
  auto result = MeasureRecovery(Stream(truth), Stream(tracked), Stream(undisturbed), window);
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->settled_before);
  EXPECT_FALSE(result->frames_to_truth);
  EXPECT_EQ(result->frames_to_undisturbed, 1);
}

TEST(TrackerRecovery, AnUntrackedArmJointIsNotBack) {
  const RecoveryWindow window{10, 20};
  motion::SkeletonStream tracked = Stream(std::vector<double>(40, 0.0));
  const int wrist = tracked.JointIndex("WristRight");
  tracked.tracked[static_cast<size_t>(20 * tracked.joint_count() + wrist)] = 0;
  const motion::SkeletonStream truth = Stream(std::vector<double>(40, 0.0));
  auto result = MeasureRecovery(truth, tracked, truth, window);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->frames_to_truth, 2);
}

TEST(TrackerRecovery, RefusesStreamsThatDoNotMatch) {
  const auto a = Stream(std::vector<double>(40, 0.0));
  const auto b = Stream(std::vector<double>(39, 0.0));
  EXPECT_FALSE(MeasureRecovery(a, b, a, RecoveryWindow{10, 20}));
  EXPECT_FALSE(MeasureRecovery(a, a, a, RecoveryWindow{0, 20}));
  EXPECT_FALSE(MeasureRecovery(a, a, a, RecoveryWindow{10, 41}));
  motion::SkeletonStream no_arm = a;
  no_arm.joint_names[static_cast<size_t>(a.JointIndex("ElbowLeft"))] = "Elbow";
  const auto missing = MeasureRecovery(a, no_arm, a, RecoveryWindow{10, 20});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().Message().find("ElbowLeft"), std::string::npos);
}

}  // namespace
}  // namespace vt::vision
