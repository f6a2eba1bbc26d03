// The depth world end to end in the library: a real recording becomes frames of a dressed body in
// each kind of room, the truth skeleton lands on the body's own pixels, a seed names one world,
// and a missing body file is an error naming it.
#include "vision/depth_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "kimore_frames.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::vision {
namespace {

// The first second is enough and keeps the test quick.
motion::SkeletonStream ShortRecording(int frames = 30) { return test::KimoreFirstFrames(frames); }

DepthWorldOptions Options(SceneKind scene, uint32_t seed) {
  DepthWorldOptions options;
  options.bodies_dir = vt::test::SharedDataDir() + "/../assets/human";
  options.body = "female_average";
  options.scene = scene;
  options.seed = seed;
  return options;
}

TEST(DepthWorld, EveryRoomShowsTheBodyItsFurnitureAndTheTruthOnTheBody) {
  const motion::SkeletonStream recording = ShortRecording();
  for (SceneKind scene : {SceneKind::kStanding, SceneKind::kChair, SceneKind::kWheelchair,
                          SceneKind::kTable, SceneKind::kArmsInFront}) {
    auto world = DepthWorld::Create(recording, Options(scene, 7), "kimore");
    ASSERT_TRUE(world) << world.error().Message();
    // The recording's span at the sensor's 30 Hz.
    const double span = recording.times.back() - recording.times.front();
    EXPECT_NEAR((*world)->frame_count(), std::floor(span * 30.0) + 1, 1.0) << SceneKindName(scene);
    std::map<SurfaceLabel, int> labels;
    int head_on_body = 0, frames = 0, valid_person = 0;
    for (int f = 0; f < (*world)->frame_count(); ++f) {
      KinectFrame truth;
      const DepthImage image = (*world)->Render(f, &truth);
      const IdealDepth& ideal = (*world)->last_ideal();
      for (SurfaceLabel label : ideal.label) ++labels[label];
      ASSERT_TRUE(truth[3]);
      const Eigen::Vector2d head = ideal.intrinsics.Project(*truth[3]);
      const int u = static_cast<int>(head.x()), v = static_cast<int>(head.y());
      ASSERT_TRUE(u >= 0 && v >= 0 && u < ideal.width() && v < ideal.height());
      head_on_body += ideal.label[ideal.index(u, v)] == SurfaceLabel::kPerson;
      for (size_t i = 0; i < ideal.label.size(); ++i) {
        valid_person += ideal.label[i] == SurfaceLabel::kPerson && image.depth_mm[i] != 0;
      }
      ++frames;
    }
    const std::string name = SceneKindName(scene);
    EXPECT_GT(labels[SurfaceLabel::kPerson], frames * 500) << name;
    EXPECT_EQ(labels.count(SurfaceLabel::kFurniture) > 0, IsSeatedScene(scene)) << name;
    if (scene == SceneKind::kArmsInFront) {
      // Facing the sensor, which stands about shoulder-high.
      EXPECT_LE(std::abs((*world)->sensor_pose().azimuth_rad), kArmsInFrontMaxTurnRad + 1e-9);
      EXPECT_GE((*world)->sensor_pose().height_m, kArmsInFrontMinSensorHeightM - 1e-9);
    }
    EXPECT_GT(labels[SurfaceLabel::kWall] + labels[SurfaceLabel::kFloor], frames * 5000) << name;
    // The Head joint sits inside the head, so its pixel shows the head (the tracker's target).
    EXPECT_EQ(head_on_body, frames) << name;
    // The sensor reads most of the body (holes: shadow, edges, dark clothes, dropouts).
    EXPECT_GT(valid_person, labels[SurfaceLabel::kPerson] / 2) << name;
  }
}

TEST(DepthWorld, ASeedNamesOneWorld) {
  const motion::SkeletonStream recording = ShortRecording();
  auto render = [&](uint32_t seed, DepthSensorKind sensor) {
    DepthWorldOptions options = Options(SceneKind::kChair, seed);
    options.sensor = sensor;
    options.body = "random";
    auto world = DepthWorld::Create(recording, options, "kimore");
    EXPECT_TRUE(world) << world.error().Message();
    std::vector<uint16_t> all;
    std::string description = (*world)->description();
    for (int f = 0; f < 5; ++f) {
      const DepthImage image = (*world)->Render(f);
      all.insert(all.end(), image.depth_mm.begin(), image.depth_mm.end());
    }
    return std::make_pair(all, description);
  };
  for (DepthSensorKind sensor : {DepthSensorKind::kKinect1, DepthSensorKind::kTimeOfFlight}) {
    const auto a = render(11, sensor);
    const auto b = render(11, sensor);
    const auto c = render(12, sensor);
    EXPECT_EQ(a.first, b.first);
    EXPECT_EQ(a.second, b.second);
    EXPECT_NE(a.first, c.first);
    EXPECT_NE(a.second, c.second);
  }
}

// A second person walks behind the patient: labelled as a bystander, never as the patient, and
// crossing the view (its pixels move from frame to frame).
TEST(DepthWorld, ABystanderWalksBehindThePatient) {
  DepthWorldOptions options = Options(SceneKind::kStanding, 21);
  options.bystander = BystanderChoice::kAlways;
  // A wide room behind the patient: draw seeds until the walk fits (most do).
  std::unique_ptr<DepthWorld> world;
  for (uint32_t seed = 21; seed < 60 && !world; ++seed) {
    options.seed = seed;
    auto created = DepthWorld::Create(ShortRecording(120), options, "kimore");
    ASSERT_TRUE(created) << created.error().Message();
    if ((*created)->has_bystander()) world = std::move(created).value();
  }
  ASSERT_TRUE(world);
  EXPECT_NE(world->description().find("walking behind"), std::string::npos);
  std::vector<double> mean_u;
  for (int f = 0; f < world->frame_count(); f += 10) {
    KinectFrame truth;
    world->Render(f, &truth);
    const IdealDepth& ideal = world->last_ideal();
    double sum_u = 0.0, behind = 0.0;
    int count = 0;
    const double patient_z = truth[0]->z();
    for (int v = 0; v < ideal.height(); ++v) {
      for (int u = 0; u < ideal.width(); ++u) {
        if (ideal.label[ideal.index(u, v)] != SurfaceLabel::kBystander) continue;
        sum_u += u;
        behind += ideal.z_m[ideal.index(u, v)] > patient_z ? 1 : 0;
        ++count;
      }
    }
    if (count > 200) {
      mean_u.push_back(sum_u / count);
      EXPECT_GT(behind / count, 0.95);  // Behind the patient, as the walk line is.
    }
  }
  // Walking across the view: in 4 s at 0.7-1.3 m/s its pixels move tens of columns.
  ASSERT_GE(mean_u.size(), 3u);
  const auto [low, high] = std::minmax_element(mean_u.begin(), mean_u.end());
  EXPECT_GT(*high - *low, 20.0);
  // kNever draws the same world without the walker.
  options.bystander = BystanderChoice::kNever;
  auto alone = DepthWorld::Create(ShortRecording(120), options, "kimore");
  ASSERT_TRUE(alone);
  EXPECT_FALSE((*alone)->has_bystander());
  EXPECT_TRUE(
      (*alone)->sensor_pose().world_to_sensor.isApprox(world->sensor_pose().world_to_sensor));
}

TEST(DepthWorld, AMissingBodyIsAnErrorNamingItsFile) {
  DepthWorldOptions options = Options(SceneKind::kStanding, 1);
  options.body = "nobody";
  auto world = DepthWorld::Create(ShortRecording(), options, "kimore");
  ASSERT_FALSE(world);
  EXPECT_NE(world.error().Message().find("nobody_hires.glb"), std::string::npos)
      << world.error().Message();
  options.body = "female_average+male_average@0.5";  // Hi-res bodies share one topology: fine.
  EXPECT_TRUE(DepthWorld::Create(ShortRecording(), options, "kimore"));
  options.bodies_dir = "/nonexistent";
  options.body = "random";
  EXPECT_FALSE(DepthWorld::Create(ShortRecording(), options, "kimore"));
}

}  // namespace
}  // namespace vt::vision
