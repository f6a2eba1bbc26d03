// The tracker with a body-part model, end to end on the library: a tiny forest trained on a few
// depth-world frames (the training path the shipped model takes, at a size a test affords)
// classifies frames of the same world mostly right, and the tracker fed by it follows the arms.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_tracker.h"
#include "vision/depth_world.h"
#include "vision/part_forest.h"
#include "vision/part_proposals.h"
#include "vision/part_training_set.h"
#include "vision/recovery_event.h"
#include "vision/tracker_recovery.h"

namespace vt::vision {
namespace {

namespace kinect = motion::kinect;

constexpr int kFrames = 24;

std::unique_ptr<DepthWorld> KimoreWorld() {
  auto stream = motion::ReadSkeletonStreamCsvFile(vt::test::SharedData("kimore_es1_p1.csv"));
  EXPECT_TRUE(stream) << stream.error().Message();
  if (!stream) return nullptr;
  DepthWorldOptions options;
  options.bodies_dir = vt::test::SharedDataDir() + "/../assets/human";
  options.body = "female_average";
  options.seed = 11;
  options.bystander = BystanderChoice::kNever;
  auto world = DepthWorld::Create(*stream, options, "kimore");
  EXPECT_TRUE(world) << world.error().Message();
  return world ? std::move(*world) : nullptr;
}

// One forest for the file's tests: trained on every other frame of the world's first kFrames.
const PartForest& TinyForest() {
  static const std::unique_ptr<PartForest> forest = [] {
    auto world = KimoreWorld();
    std::vector<PartTrainingImage> images;
    PartTrainingOptions options;
    options.frame_step = 2;
    options.max_frames = kFrames;
    if (world) AppendPartTrainingImages(world.get(), options, &images);
    PartForestOptions forest_options;
    forest_options.class_count = kBodyPartClassCount;
    forest_options.trees = 2;
    forest_options.max_depth = 12;
    forest_options.pixels_per_image = 1500;
    forest_options.threads = 2;
    auto trained = PartForest::Train(images, forest_options);
    EXPECT_TRUE(trained) << trained.error().Message();
    return trained ? std::make_unique<PartForest>(std::move(*trained)) : nullptr;
  }();
  return *forest;
}

TEST(DepthTrackerParts, TheForestLabelsFramesOfItsWorldMostlyRight) {
  const PartForest& forest = TinyForest();
  ASSERT_EQ(forest.class_count(), kBodyPartClassCount);
  auto world = KimoreWorld();
  ASSERT_NE(world, nullptr);
  PartTrainingOptions options;
  options.frame_step = 2;
  options.max_frames = kFrames;
  options.mirror = false;
  std::vector<PartTrainingImage> frames;
  AppendPartTrainingImages(world.get(), options, &frames);
  int right = 0, labelled = 0;
  std::vector<float> posterior(kBodyPartClassCount);
  for (const PartTrainingImage& frame : frames) {
    for (int v = 0; v < frame.depth.height(); v += 3) {
      for (int u = 0; u < frame.depth.width(); u += 3) {
        const uint8_t truth = frame.labels[static_cast<size_t>(v * frame.depth.width() + u)];
        if (truth == kUnlabelledPixel) continue;
        forest.Classify(frame.depth, u, v, posterior.data());
        const int best = static_cast<int>(std::max_element(posterior.begin(), posterior.end()) -
                                          posterior.begin());
        right += best == truth ? 1 : 0;
        ++labelled;
      }
    }
  }
  ASSERT_GT(labelled, 1000);
  // Twenty classes, chance 5 %; a model that learnt nothing gets the largest class, the trunk.
  EXPECT_GT(static_cast<double>(right) / labelled, 0.6);
}

TEST(DepthTrackerParts, TheTrackerWithPartsFollowsTheArms) {
  auto forest = std::make_shared<const PartForest>(TinyForest());
  DepthTrackerOptions options;
  options.parts = forest;
  DepthTracker tracker(options);
  auto world = KimoreWorld();
  ASSERT_NE(world, nullptr);
  int tracked = 0, wrists_near = 0, wrists = 0;
  for (int f = 0; f < kFrames; ++f) {
    KinectFrame truth;
    const DepthImage image = world->Render(f, &truth);
    const DepthTrackedBody body = tracker.Track(image);
    if (!body.tracked) continue;
    ++tracked;
    const int joints[2] = {7, 10};  // WristLeft, WristRight in kDepthTrackerJoints.
    for (int side = 0; side < 2; ++side) {
      const auto& true_wrist = truth[kinect::kWrist[side]];
      if (!true_wrist) continue;
      ++wrists;
      wrists_near += (body.positions[joints[side]] - *true_wrist).norm() < 0.10 ? 1 : 0;
    }
  }
  EXPECT_GE(tracked, kFrames - 3);
  EXPECT_GE(wrists_near, wrists * 8 / 10);
}

// Issue #19's recovery: after the person leaves and comes back, or after the right arm was hidden
// behind a board, the tracker is back on its own undisturbed output within 3 frames (the truth is
// the eval-tracker measurement's job: a tiny forest is not accurate enough to ask for 5 cm).
TEST(DepthTrackerParts, TheTrackerComesBackWithinThreeFramesAfterAnEvent) {
  auto forest = std::make_shared<const PartForest>(TinyForest());
  DepthTrackerOptions options;
  options.parts = forest;
  const RecoveryWindow window{6, 14};
  constexpr int kTrackedFrames = 22;
  for (RecoveryEvent event : {RecoveryEvent::kLeave, RecoveryEvent::kArmOccluded}) {
    SCOPED_TRACE(std::string(RecoveryEventName(event)));
    auto world = KimoreWorld();
    ASSERT_NE(world, nullptr);
    DepthTracker undisturbed_tracker(options), tracker(options);
    motion::SkeletonStream truth = EmptyKinectStream(), undisturbed, tracked;
    undisturbed.joint_names = tracked.joint_names = DepthTracker::JointNames();
    int lost_in_event = 0;
    for (int f = 0; f < kTrackedFrames; ++f) {
      KinectFrame joints;
      DepthImage image = world->Render(f, &joints);
      AppendKinectFrame(joints, f / 30.0, &truth);
      AppendTrackedFrame(undisturbed_tracker.Track(image), f / 30.0, &undisturbed);
      if (window.Contains(f)) {
        if (event == RecoveryEvent::kLeave) {
          RemovePerson(world->last_ideal(), &image);
        } else {
          OccludeRightArm(joints, &image);
        }
      }
      const DepthTrackedBody body = tracker.Track(image);
      lost_in_event += window.Contains(f) && !body.tracked ? 1 : 0;
      AppendTrackedFrame(body, f / 30.0, &tracked);
    }
    // The event happened: nobody is tracked while nobody is there.
    if (event == RecoveryEvent::kLeave) {
      EXPECT_EQ(lost_in_event, window.end - window.first);
    }
    auto recovery = MeasureRecovery(truth, tracked, undisturbed, window);
    ASSERT_TRUE(recovery) << recovery.error().Message();
    ASSERT_TRUE(recovery->frames_to_undisturbed);
    EXPECT_LE(*recovery->frames_to_undisturbed, kRecoveryFrameGoal);
  }
}

}  // namespace
}  // namespace vt::vision
