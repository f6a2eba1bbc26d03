// Depth synthesis: the capsule body rendered where the skeleton puts it, and the Kinect noise
// model's statistics (quantisation growing with z^2, holes at edges, dropouts, determinism).
#include "vision/depth_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_segmentation.h"

namespace vt::vision {
namespace {

TEST(DepthImage, ProjectInvertsUnproject) {
  DepthIntrinsics k;
  const Eigen::Vector3d p = k.Unproject(100.0, 50.0, 2.0);
  const Eigen::Vector2d px = k.Project(p);
  EXPECT_NEAR(px.x(), 100.0, 1e-9);
  EXPECT_NEAR(px.y(), 50.0, 1e-9);
  // Column grows with x (the sensor's left), row grows downward.
  EXPECT_GT(k.Unproject(300, 120, 2.0).x(), k.Unproject(20, 120, 2.0).x());
  EXPECT_GT(k.Unproject(160, 10, 2.0).y(), k.Unproject(160, 230, 2.0).y());
}

TEST(DepthSynthesis, SphereAppearsAtItsDepthAndPlace) {
  DepthIntrinsics k;
  DepthScene scene;
  scene.floor = false;
  scene.wall = false;
  const Eigen::Vector3d centre(0.3, 0.1, 2.0);
  const DepthImage image = RenderDepth({{centre, centre, 0.1}}, scene, k, 0);
  const Eigen::Vector2d px = k.Project(centre);
  const int u = static_cast<int>(px.x()), v = static_cast<int>(px.y());
  EXPECT_NEAR(image.at(u, v), 1900, 3);  // The sphere's front, 10 cm before its centre.
  EXPECT_EQ(image.at(5, 5), 0);          // Nothing else in the scene.
}

TEST(DepthSynthesis, FloorAndWallFillTheBackground) {
  DepthIntrinsics k;
  const DepthImage image = RenderDepth({}, DepthScene{}, k, 0);
  EXPECT_EQ(image.at(160, 20), 3600);   // The wall.
  EXPECT_LT(image.at(160, 239), 3600);  // The floor, nearer at the bottom.
  EXPECT_GT(image.at(160, 239), 0);
}

TEST(DepthSynthesis, KinectNoiseQuantisesMoreWithDistanceAndIsDeterministic) {
  DepthIntrinsics k;
  auto flat = [&](uint16_t mm) {
    DepthImage image = DepthImage::Empty(k);
    std::fill(image.depth_mm.begin(), image.depth_mm.end(), mm);
    return image;
  };
  KinectNoise noise;
  auto spread = [&](uint16_t mm, uint32_t seed) {
    std::mt19937 rng(seed);
    DepthImage image = flat(mm);
    ApplyKinectNoise(noise, &rng, &image);
    double sum = 0, sum2 = 0;
    int n = 0, holes = 0;
    for (const uint16_t d : image.depth_mm) {
      if (d == 0) {
        ++holes;
        continue;
      }
      sum += d;
      sum2 += static_cast<double>(d) * d;
      ++n;
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, mm, 0.01 * mm);
    EXPECT_NEAR(static_cast<double>(holes) / static_cast<double>(image.depth_mm.size()),
                noise.dropout_probability, 0.005);
    return std::sqrt(sum2 / n - mean * mean);
  };
  const double near = spread(1000, 1);
  const double far = spread(3000, 1);
  // sigma ~ z^2: nine times larger at three times the distance (within sampling and steps).
  EXPECT_GT(far / near, 5.0);
  std::mt19937 a(5), b(5);
  DepthImage ia = flat(2000), ib = flat(2000);
  ApplyKinectNoise(noise, &a, &ia);
  ApplyKinectNoise(noise, &b, &ib);
  EXPECT_TRUE(ia.depth_mm == ib.depth_mm);
}

TEST(DepthSynthesis, SilhouetteEdgesGetHoles) {
  DepthIntrinsics k;
  DepthScene scene;
  const Eigen::Vector3d centre(0.0, 0.0, 2.0);
  DepthImage image = RenderDepth({{centre, centre, 0.3}}, scene, k, 0);
  const DepthImage clean = image;
  std::mt19937 rng(3);
  KinectNoise noise;
  noise.dropout_probability = 0.0;
  ApplyKinectNoise(noise, &rng, &image);
  int edges = 0, edge_holes = 0;
  for (int v = 1; v + 1 < k.height; ++v) {
    for (int u = 1; u + 1 < k.width; ++u) {
      const int d = clean.at(u, v);
      if (std::abs(clean.at(u + 1, v) - d) > 50 || std::abs(clean.at(u, v + 1) - d) > 50) {
        ++edges;
        edge_holes += image.at(u, v) == 0 ? 1 : 0;
      }
    }
  }
  ASSERT_GT(edges, 50);
  EXPECT_GT(static_cast<double>(edge_holes) / edges, 0.3);
}

TEST(DepthSynthesis, RealRecordingRendersAPersonTheSegmentationFinds) {
  auto stream = motion::ReadSkeletonStreamCsvFile(test::SharedData("kimore_es1_p1.csv"));
  ASSERT_TRUE(stream.ok());
  motion::SkeletonStream placed = PlaceBeforeSensor(*stream, 2.3);
  const int base = placed.JointIndex("SpineBase");
  EXPECT_TRUE(test::Near(placed.position(0, base), {0.0, -0.4, 2.3}, 1e-9));
  placed.times.resize(3);
  placed.positions.resize(3 * static_cast<size_t>(placed.joint_count()));
  placed.tracked.resize(3 * static_cast<size_t>(placed.joint_count()));
  const auto frames = SynthesizeDepth(placed, {});
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].timestamp_us, 33000u);  // The CSV keeps t to the millisecond.
  const PersonSegment person = SegmentPerson(frames[0]);
  ASSERT_TRUE(person.found);
  EXPECT_GT(person.pixel_count, 3000);
  // The person's points are all nearer than the wall, and none is floor.
  for (const auto& p : person.cloud) EXPECT_LT(p.z(), 3.0f);
}

}  // namespace
}  // namespace vt::vision
