// The training worlds' augmentation (vision/training_augmentation.h): arms turned into poses the
// recording never held but kept whole, boards held in front of the body that the sensor sees and
// that are labelled furniture, and nothing else about the world changed.
#include "vision/training_augmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kimore_frames.h"
#include "motion/kinect_joints.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_world.h"

namespace vt::vision {
namespace {

namespace kinect = motion::kinect;

motion::SkeletonStream Recording(int frames) { return test::KimoreFirstFrames(frames); }

double Distance(const KinectFrame& frame, int a, int b) {
  return (*frame[static_cast<size_t>(a)] - *frame[static_cast<size_t>(b)]).norm();
}

double AngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(TrainingAugmentation, TurnedArmsKeepTheirBonesTheTrunkAndAnElbowThatBends) {
  auto placed = RecordingToWorld(Recording(300), 1.0, "kimore");
  ASSERT_TRUE(placed) << placed.error().Message();
  WorldRecording turned = *placed;
  std::mt19937 rng(3);
  const double max_rad = 30.0 * M_PI / 180.0;
  JitterArms(max_rad, &rng, &turned);
  double largest_turn = 0.0;
  for (size_t f = 0; f < turned.frames.size(); ++f) {
    const KinectFrame& before = placed->frames[f];
    const KinectFrame& after = turned.frames[f];
    for (int joint : {kinect::kSpineBase, kinect::kSpineMid, kinect::kSpineShoulder, kinect::kHead,
                      kinect::kShoulderLeft, kinect::kShoulderRight, kinect::kHipLeft}) {
      ASSERT_EQ(*before[static_cast<size_t>(joint)], *after[static_cast<size_t>(joint)]);
    }
    for (int side = 0; side < 2; ++side) {
      const int s = kinect::kShoulder[side], e = kinect::kElbow[side], w = kinect::kWrist[side];
      EXPECT_NEAR(Distance(before, s, e), Distance(after, s, e), 1e-9);
      EXPECT_NEAR(Distance(before, e, w), Distance(after, e, w), 1e-9);
      EXPECT_NEAR(Distance(before, w, kinect::kWrist[side] + 1),
                  Distance(after, w, kinect::kWrist[side] + 1), 1e-9);  // the hand
      const Eigen::Vector3d upper_before = *before[e] - *before[s];
      const Eigen::Vector3d upper_after = *after[e] - *after[s];
      const double turn = AngleRad(upper_before, upper_after);
      // Abduction and flexion of at most max_rad each.
      EXPECT_LE(turn, 2.0 * max_rad + 1e-9);
      largest_turn = std::max(largest_turn, turn);
      const double bend = AngleRad(upper_after, *after[w] - *after[e]);
      EXPECT_LE(bend, 2.44 + 1e-6);
    }
  }
  // Ten seconds of slow curves reach well into the range.
  EXPECT_GT(largest_turn, 0.5 * max_rad);

  WorldRecording untouched = *placed;
  JitterArms(0.0, &rng, &untouched);
  EXPECT_EQ(*untouched.frames[10][kinect::kWristLeft], *placed->frames[10][kinect::kWristLeft]);
}

// The KIMORE recording with its left arm held where it is in the first frame (relative to the
// shoulder), so that only the right arm moves.
WorldRecording WithTheLeftArmStill(const WorldRecording& world) {
  WorldRecording still = world;
  const KinectFrame& first = world.frames[0];
  const Eigen::Vector3d shoulder0 = *first[kinect::kShoulderLeft];
  for (KinectFrame& frame : still.frames) {
    for (int joint : {kinect::kElbowLeft, kinect::kWristLeft, kinect::kHandLeft, 21, 22}) {
      frame[static_cast<size_t>(joint)] =
          *frame[kinect::kShoulderLeft] + (*first[static_cast<size_t>(joint)] - shoulder0);
    }
  }
  return still;
}

TEST(TrainingAugmentation, TheStillArmRestsAcrossTheFrontOfTheBodyInHalfTheWorlds) {
  auto placed = RecordingToWorld(Recording(300), 1.0, "kimore");
  ASSERT_TRUE(placed) << placed.error().Message();
  const WorldRecording one_arm = WithTheLeftArmStill(*placed);
  int rested_worlds = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    WorldRecording world = one_arm;
    std::mt19937 rng(seed);
    if (!RestIdleArm(&rng, &world)) {
      EXPECT_EQ(*world.frames[50][kinect::kWristLeft], *one_arm.frames[50][kinect::kWristLeft]);
      continue;
    }
    ++rested_worlds;
    for (size_t f = 0; f < world.frames.size(); ++f) {
      const KinectFrame& before = one_arm.frames[f];
      const KinectFrame& after = world.frames[f];
      for (int joint : {kinect::kSpineMid, kinect::kShoulderLeft, kinect::kShoulderRight,
                        kinect::kElbowRight, kinect::kWristRight, kinect::kHead}) {
        ASSERT_EQ(*before[static_cast<size_t>(joint)], *after[static_cast<size_t>(joint)]);
      }
      const int s = kinect::kShoulderLeft, e = kinect::kElbowLeft, w = kinect::kWristLeft;
      EXPECT_NEAR(Distance(before, s, e), Distance(after, s, e), 1e-9);
      EXPECT_NEAR(Distance(before, e, w), Distance(after, e, w), 1e-9);
      EXPECT_NEAR(Distance(before, w, kinect::kHandLeft), Distance(after, w, kinect::kHandLeft),
                  1e-9);
      // The elbow below the shoulder and ahead of it (the person faces +Z); the wrist ahead of
      // the spine and past the elbow toward the other side.
      const Eigen::Vector3d upper = *after[e] - *after[s];
      EXPECT_LT(upper.y(), -0.7 * upper.norm());
      EXPECT_GT(upper.z(), std::sin(5.0 * M_PI / 180.0) * upper.norm());
      const Eigen::Vector3d inward = (*after[kinect::kShoulderRight] - *after[s]).normalized();
      EXPECT_GT((*after[w] - *after[e]).dot(inward), 0.05);
      EXPECT_GT(after[w]->z(), after[kinect::kSpineMid]->z() + 0.05);
    }
  }
  EXPECT_GE(rested_worlds, 3);
  EXPECT_LE(rested_worlds, 9);

  // Both arms still: no recording of one arm, nothing rests.
  WorldRecording both_still = WithTheLeftArmStill(*placed);
  for (KinectFrame& frame : both_still.frames) {
    for (int joint : {kinect::kElbowRight, kinect::kWristRight, kinect::kHandRight, 23, 24}) {
      frame[static_cast<size_t>(joint)] =
          *frame[kinect::kShoulderRight] + (*placed->frames[0][static_cast<size_t>(joint)] -
                                            *placed->frames[0][kinect::kShoulderRight]);
    }
  }
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    EXPECT_FALSE(RestIdleArm(&rng, &both_still));
  }
}

TEST(TrainingAugmentation, ABoardFacesTheSensorBetweenItAndTheJoint) {
  KinectFrame truth;
  truth[kinect::kElbowRight] = Eigen::Vector3d(0.3, 0.1, 2.0);
  OccluderPass pass;
  pass.joint = kinect::kElbowRight;
  pass.gap_m = 0.4;
  pass.width_m = 0.3;
  pass.height_m = 0.5;
  const auto board = OccluderMesh(pass, truth);
  ASSERT_TRUE(board);
  EXPECT_EQ(board->label, SurfaceLabel::kFurniture);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : board->positions) centre += p.cast<double>();
  centre /= static_cast<double>(board->positions.size());
  // On the joint's ray, gap_m nearer the sensor.
  EXPECT_NEAR(centre.norm(), truth[kinect::kElbowRight]->norm() - 0.4, 1e-5);
  EXPECT_LT(AngleRad(centre, *truth[kinect::kElbowRight]), 1e-5);

  pass.joint = kinect::kWristLeft;  // not in the truth
  EXPECT_FALSE(OccluderMesh(pass, truth));
  pass.joint = kinect::kElbowRight;
  pass.gap_m = 1.8;  // would sit 0.2 m from the lens
  EXPECT_FALSE(OccluderMesh(pass, truth));
}

TEST(TrainingAugmentation, BoardsHideTheBodyForAWhileAndChangeNothingElse) {
  const motion::SkeletonStream recording = Recording(90);
  DepthWorldOptions plain;
  plain.bodies_dir = vt::test::SharedDataDir() + "/../assets/human";
  plain.body = "female_average";
  plain.scene = SceneKind::kStanding;  // no furniture of its own
  plain.bystander = BystanderChoice::kNever;
  plain.seed = 11;
  DepthWorldOptions boards = plain;
  boards.augmentation.occluders = true;
  auto a = DepthWorld::Create(recording, plain, "kimore");
  auto b = DepthWorld::Create(recording, boards, "kimore");
  ASSERT_TRUE(a) << a.error().Message();
  ASSERT_TRUE(b) << b.error().Message();
  ASSERT_EQ((*a)->frame_count(), (*b)->frame_count());
  EXPECT_NE((*b)->description().find("boards held in front"), std::string::npos);
  int hidden_frames = 0;
  for (int f = 0; f < (*a)->frame_count(); ++f) {
    const DepthImage plain_image = (*a)->Render(f);
    const DepthImage image = (*b)->Render(f);
    const IdealDepth& ideal = (*b)->last_ideal();
    const IdealDepth& plain_ideal = (*a)->last_ideal();
    int board = 0, hidden_person = 0;
    for (size_t i = 0; i < ideal.label.size(); ++i) {
      if (ideal.label[i] != SurfaceLabel::kFurniture) continue;
      ++board;
      hidden_person += plain_ideal.label[i] == SurfaceLabel::kPerson;
    }
    if (board == 0) {
      // Without a board the frame is the plain world's, byte for byte (noise included).
      ASSERT_EQ(image.depth_mm, plain_image.depth_mm) << "frame " << f;
    } else {
      ++hidden_frames;
      EXPECT_GT(hidden_person, 0) << "frame " << f;
      EXPECT_NE(image.depth_mm, plain_image.depth_mm) << "frame " << f;
    }
  }
  // One pass of 0.4-1.5 s in a 3 s recording.
  EXPECT_GE(hidden_frames, 10);
  EXPECT_LE(hidden_frames, 46);
}

}  // namespace
}  // namespace vt::vision
