// Recordings into the room's frame and the sensor placed in it: the trunk stands along +Y with
// its hips along +X over the origin, a mirrored capture is mirrored back, seated legs sit, and
// every drawn sensor placement keeps the upper body in view within the stated ranges.
#include "vision/recording_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motion/skeleton_stream_csv.h"
#include "shared_body.h"
#include "test_support.h"
#include "vision/depth_sensor_pose.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;

motion::SkeletonStream Kimore() {
  auto stream = motion::ReadSkeletonStreamCsvFile(vt::test::SharedDataDir() + "/kimore_es1_p1.csv");
  EXPECT_TRUE(stream) << stream.error().Message();
  return stream ? *stream : motion::SkeletonStream{};
}

const HumanBody& Body() { return test::SharedBody("female_average_lowpoly"); }

TEST(RecordingWorld, TheTrunkStandsUpAndTheHipsRunAlongXOverTheOrigin) {
  auto world = RecordingToWorld(Kimore(), 0.95, "kimore");
  ASSERT_TRUE(world) << world.error().Message();
  Vector3d up = Vector3d::Zero(), left = Vector3d::Zero();
  for (const KinectFrame& frame : world->frames) {
    if (frame[0] && frame[20]) up += *frame[20] - *frame[0];
    if (frame[12] && frame[16]) left += *frame[12] - *frame[16];
  }
  EXPECT_GT(up.normalized().y(), 0.9999);
  EXPECT_GT(left.normalized().x(), 0.999);
  ASSERT_TRUE(world->frames.front()[0]);
  EXPECT_TRUE(vt::test::Near(*world->frames.front()[0], Vector3d(0, 0.95, 0), 1e-9));
  // The feet point forward (+Z): the recording is right-handed.
  ASSERT_TRUE(world->frames.front()[14] && world->frames.front()[15]);
  EXPECT_GT((*world->frames.front()[15] - *world->frames.front()[14]).z(), 0.0);
}

TEST(RecordingWorld, AMirroredCaptureIsMirroredBack) {
  const motion::SkeletonStream original = Kimore();
  motion::SkeletonStream mirrored = original;
  for (Vector3d& p : mirrored.positions) p.x() = -p.x();
  auto a = RecordingToWorld(original, 0.95, "original");
  auto b = RecordingToWorld(mirrored, 0.95, "mirrored");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->frames.size(), b->frames.size());
  double worst = 0.0;
  for (size_t f = 0; f < a->frames.size(); ++f) {
    for (size_t j = 0; j < 25; ++j) {
      if (a->frames[f][j] && b->frames[f][j]) {
        worst = std::max(worst, (*a->frames[f][j] - *b->frames[f][j]).norm());
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(RecordingWorld, AStreamWithoutATrunkIsAnErrorNamingIt) {
  motion::SkeletonStream stream;
  stream.joint_names = {"WristLeft"};
  stream.AppendFrame(0.0, {Vector3d(0, 1, 2)}, {1});
  auto world = RecordingToWorld(stream, 0.95, "wrists.csv");
  ASSERT_FALSE(world);
  EXPECT_NE(world.error().Message().find("wrists.csv"), std::string::npos);
}

TEST(RecordingWorld, SeatedLegsSitOnTheFloorWithLevelThighs) {
  auto world = RecordingToWorld(Kimore(), SeatedSpineBaseHeight(Body()), "kimore");
  ASSERT_TRUE(world);
  SeatLegs(Body(), &*world);
  for (const KinectFrame& frame : world->frames) {
    for (int s : {0, 1}) {
      const int hip = s == 0 ? 12 : 16;
      ASSERT_TRUE(frame[hip] && frame[hip + 1] && frame[hip + 2] && frame[hip + 3]);
      EXPECT_NEAR(frame[hip + 1]->y(), frame[hip]->y(), 1e-9);  // Level thigh.
      EXPECT_GT(frame[hip + 1]->z() - frame[hip]->z(), 0.3);    // Reaching forward.
      EXPECT_GT(frame[hip + 2]->y(), 0.0);                      // Ankle above the floor,
      EXPECT_LT(frame[hip + 2]->y(), 0.25);                     // not in the air.
    }
  }
}

TEST(DepthSensorPose, ThePersonFacesTheSensorWithTheirLeftOnItsRight) {
  const DepthSensorPose pose = SensorPose(1.0, 2.0, 0.0, 0.0);
  const DepthIntrinsics intrinsics;
  const Vector3d origin = pose.ToSensor(Vector3d(0, 1.0, 0));
  EXPECT_NEAR(origin.z(), 2.0, 1e-9);
  EXPECT_NEAR(intrinsics.Project(origin).x(), intrinsics.width / 2.0, 1e-6);
  EXPECT_NEAR(intrinsics.Project(origin).y(), intrinsics.height / 2.0, 1e-6);
  // The person's left (+X) is the sensor's right: a smaller column (DepthIntrinsics mirrors).
  const Vector3d left = pose.ToSensor(Vector3d(0.2, 1.0, 0));
  EXPECT_LT(intrinsics.Project(left).x(), intrinsics.width / 2.0 - 5);
  // Tilted up, a point level with the sensor moves down the image.
  const DepthSensorPose up = SensorPose(1.0, 2.0, 0.0, 10.0 * std::numbers::pi / 180);
  EXPECT_GT(intrinsics.Project(up.ToSensor(Vector3d(0, 1.0, 0))).y(), intrinsics.height / 2.0 + 5);
}

TEST(DepthSensorPose, DrawnPlacementsStayInTheirRangesAndKeepTheUpperBodyInView) {
  auto world = RecordingToWorld(Kimore(), 0.95, "kimore");
  ASSERT_TRUE(world);
  const DepthIntrinsics intrinsics;
  const SensorPlacementRanges ranges;
  int drawn_count = 0;
  double nearest = 10, farthest = 0;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    bool drawn = false;
    const DepthSensorPose pose = RandomDepthSensorPose(*world, intrinsics, ranges, &rng, &drawn);
    drawn_count += drawn ? 1 : 0;
    EXPECT_TRUE(UpperBodyInView(*world, pose, intrinsics, ranges)) << seed;
    EXPECT_GE(pose.height_m, ranges.height_min_m);
    EXPECT_LE(pose.height_m, ranges.height_max_m);
    EXPECT_LE(std::abs(pose.tilt_rad), ranges.tilt_max_rad);
    EXPECT_LE(std::abs(pose.azimuth_rad), ranges.azimuth_max_rad);
    nearest = std::min(nearest, pose.distance_m);
    farthest = std::max(farthest, pose.distance_m);
    std::mt19937 again(seed);
    EXPECT_TRUE(RandomDepthSensorPose(*world, intrinsics, ranges, &again)
                    .world_to_sensor.isApprox(pose.world_to_sensor));
  }
  EXPECT_EQ(drawn_count, 20);
  EXPECT_LT(farthest - nearest, 2.5 + 1e-9);
  EXPECT_GT(farthest - nearest, 0.5);  // Placements vary.
}

}  // namespace
}  // namespace vt::vision
