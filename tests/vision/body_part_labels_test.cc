// The part classifier's ground truth: on a depth-world frame every joint part lies round its true
// joint, left parts on the person's left, every upper-body part is seen on a person facing the
// sensor, clutter takes its own classes, and mirroring a training image swaps the sides.
#include "vision/body_part_labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "kimore_frames.h"
#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_world.h"
#include "vision/part_training_set.h"

namespace vt::vision {
namespace {

namespace kinect = motion::kinect;

motion::SkeletonStream FirstFrames(int frames) { return test::KimoreFirstFrames(frames); }

std::unique_ptr<DepthWorld> World(SceneKind scene, uint32_t seed,
                                  BystanderChoice bystander = BystanderChoice::kNever) {
  DepthWorldOptions options;
  options.bodies_dir = vt::test::SharedDataDir() + "/../assets/human";
  options.body = "male_average";
  options.scene = scene;
  options.seed = seed;
  options.bystander = bystander;
  auto world = DepthWorld::Create(FirstFrames(6), options, "kimore");
  EXPECT_TRUE(world) << world.error().Message();
  return world ? std::move(*world) : nullptr;
}

struct Labelled {
  std::vector<uint8_t> labels;
  KinectFrame truth;
  IdealDepth ideal;
};

Labelled FirstFrame(DepthWorld* world) {
  Labelled out;
  world->Render(0, &out.truth);
  out.ideal = world->last_ideal();
  out.labels = BodyPartLabels(out.ideal, RigLimbParts(world->body()), out.truth);
  return out;
}

TEST(BodyPartLabels, JointPartsSurroundTheirJointsOnTheirSide) {
  auto world = World(SceneKind::kStanding, 3);
  ASSERT_NE(world, nullptr);
  const Labelled frame = FirstFrame(world.get());
  std::map<int, int> counts;
  for (int v = 0; v < frame.ideal.height(); ++v) {
    for (int u = 0; u < frame.ideal.width(); ++u) {
      const size_t i = frame.ideal.index(u, v);
      const int part = frame.labels[i];
      ++counts[part];
      const Eigen::Vector3d p = frame.ideal.intrinsics.Unproject(u, v, frame.ideal.z_m[i]);
      for (int side = 0; side < 2; ++side) {
        if (part == kWristPart[side]) {
          EXPECT_LT((p - *frame.truth[kinect::kWrist[side]]).norm(), kWristPartRadiusM + 1e-6);
        }
        if (part == kElbowPart[side]) {
          EXPECT_LT((p - *frame.truth[kinect::kElbow[side]]).norm(), kElbowPartRadiusM + 1e-6);
        }
        if (part == kShoulderPart[side]) {
          EXPECT_LT((p - *frame.truth[kinect::kShoulder[side]]).norm(),
                    kShoulderPartRadiusM + 1e-6);
        }
        // A hand's pixels are nearer its own wrist than the other one.
        if (part == kHandPart[side]) {
          EXPECT_LT((p - *frame.truth[kinect::kWrist[side]]).norm(),
                    (p - *frame.truth[kinect::kWrist[1 - side]]).norm());
        }
      }
    }
  }
  // A person facing the sensor with the arms down shows every upper-body part.
  for (int part = kPartHead; part <= kPartHandRight; ++part) {
    EXPECT_GT(counts[part], 5) << BodyPartName(part);
  }
  EXPECT_GT(counts[kPartLegs], 200);
  EXPECT_GT(counts[kPartBackground], 10000);
  EXPECT_EQ(counts[kPartOtherPerson], 0);
}

TEST(BodyPartLabels, ChairsAndPassersByTakeTheirOwnClasses) {
  auto world = World(SceneKind::kWheelchair, 5, BystanderChoice::kAlways);
  ASSERT_NE(world, nullptr);
  ASSERT_TRUE(world->has_bystander());
  bool seen_walker = false;
  bool seen_chair = false;
  for (int f = 0; f < world->frame_count(); ++f) {
    KinectFrame truth;
    world->Render(f, &truth);
    const IdealDepth& ideal = world->last_ideal();
    const auto labels = BodyPartLabels(ideal, RigLimbParts(world->body()), truth);
    for (size_t i = 0; i < labels.size(); ++i) {
      EXPECT_EQ(labels[i] == kPartOtherPerson, ideal.label[i] == SurfaceLabel::kBystander);
      EXPECT_EQ(labels[i] == kPartFurniture, ideal.label[i] == SurfaceLabel::kFurniture);
      seen_walker = seen_walker || labels[i] == kPartOtherPerson;
      seen_chair = seen_chair || labels[i] == kPartFurniture;
    }
  }
  EXPECT_TRUE(seen_chair);
  EXPECT_TRUE(seen_walker);
}

TEST(PartTrainingSet, LabelsTheReadingsInRangeAndMirrorsSwapSides) {
  auto world = World(SceneKind::kStanding, 3);
  ASSERT_NE(world, nullptr);
  std::vector<PartTrainingImage> images;
  PartTrainingOptions options;
  options.frame_step = 3;
  const int appended = AppendPartTrainingImages(world.get(), options, &images);
  // Frames 0 and 3 of six, each with its mirror.
  ASSERT_EQ(appended, 4);
  ASSERT_EQ(images.size(), 4u);
  const PartTrainingImage& mirrored = images[0];
  const PartTrainingImage& image = images[1];
  const int w = image.depth.width();
  int labelled = 0;
  for (size_t i = 0; i < image.labels.size(); ++i) {
    if (image.labels[i] == kUnlabelledPixel) continue;
    ++labelled;
    EXPECT_NE(image.depth.depth_mm[i], 0);
    const size_t v = i / static_cast<size_t>(w);
    const size_t u = i % static_cast<size_t>(w);
    const size_t m = v * static_cast<size_t>(w) + (static_cast<size_t>(w) - 1 - u);
    EXPECT_EQ(mirrored.depth.depth_mm[m], image.depth.depth_mm[i]);
    EXPECT_EQ(mirrored.labels[m], MirroredBodyPart(image.labels[i]));
  }
  // Every reading out to where a person is looked for, and nothing farther.
  int in_range = 0;
  for (size_t i = 0; i < image.labels.size(); ++i) {
    const int mm = image.depth.depth_mm[i];
    const bool near = mm >= 500 && mm <= static_cast<int>(kPartSearchMaxDepthM * 1000.0);
    in_range += near ? 1 : 0;
    if (near) {
      EXPECT_NE(image.labels[i], kUnlabelledPixel) << i;
    }
  }
  EXPECT_GT(in_range, 3000);
  EXPECT_GE(labelled, in_range);
  EXPECT_LT(labelled, in_range + 200);  // Only the person's own pixels beyond the range.
  EXPECT_EQ(MirroredBodyPart(kPartElbowLeft), kPartElbowRight);
  EXPECT_EQ(MirroredBodyPart(kPartHandRight), kPartHandLeft);
  EXPECT_EQ(MirroredBodyPart(kPartHead), kPartHead);
}

}  // namespace
}  // namespace vt::vision
