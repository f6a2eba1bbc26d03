// The depth tracker on real recordings turned into depth: ../shared/data skeleton streams drive
// the capsule body, rendered with Kinect noise 2.3 m from the sensor; the tracker's joints are
// compared with the recording's. Prints mean error per joint and the shoulder-elevation error.
#include "vision/depth_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_synthesis.h"

namespace vt::vision {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Angle (degrees) between the upper arm and the trunk's downward axis: shoulder elevation.
double ElevationDeg(const Eigen::Vector3d& spine_base, const Eigen::Vector3d& spine_shoulder,
                    const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow) {
  const Eigen::Vector3d down = (spine_base - spine_shoulder).normalized();
  const Eigen::Vector3d arm = (elbow - shoulder).normalized();
  return std::acos(std::clamp(down.dot(arm), -1.0, 1.0)) * kRadToDeg;
}

struct Accuracy {
  std::map<std::string, double> error_sum;
  std::map<std::string, int> error_count;
  double elevation_sum = 0.0;
  int elevation_count = 0;
  int frames = 0;
  int tracked = 0;

  double Mean(const std::string& joint) const {
    auto it = error_sum.find(joint);
    return it == error_sum.end() ? NAN : it->second / error_count.at(joint);
  }
  void Add(const Accuracy& other) {
    for (const auto& [joint, sum] : other.error_sum) {
      error_sum[joint] += sum;
      error_count[joint] += other.error_count.at(joint);
    }
    elevation_sum += other.elevation_sum;
    elevation_count += other.elevation_count;
    frames += other.frames;
    tracked += other.tracked;
  }
  double MeanElevation() const { return elevation_sum / std::max(elevation_count, 1); }
};

// Tracks `frames` frames (all when <= 0) of the recording and adds its errors to `acc`.
void Evaluate(const std::string& file, int max_frames, uint32_t seed, Accuracy* acc,
              const DepthIntrinsics& intrinsics = {}) {
  auto stream = motion::ReadSkeletonStreamCsvFile(test::SharedData(file));
  ASSERT_TRUE(stream.ok()) << stream.error().Message();
  motion::SkeletonStream placed = PlaceBeforeSensor(*stream);
  if (max_frames > 0 && placed.frame_count() > max_frames) {
    const auto joints = static_cast<size_t>(placed.joint_count());
    placed.times.resize(static_cast<size_t>(max_frames));
    placed.positions.resize(static_cast<size_t>(max_frames) * joints);
    placed.tracked.resize(static_cast<size_t>(max_frames) * joints);
  }
  DepthSynthesisOptions options;
  options.intrinsics = intrinsics;
  options.seed = seed;
  const auto images = SynthesizeDepth(placed, options);
  DepthTracker tracker;
  const auto names = DepthTracker::JointNames();
  for (int f = 0; f < placed.frame_count(); ++f) {
    const DepthTrackedBody body = tracker.Track(images[static_cast<size_t>(f)]);
    ++acc->frames;
    if (!body.tracked) continue;
    ++acc->tracked;
    // Every tracked frame counts, the first ones of a (re)lock included.
    for (size_t j = 0; j < names.size(); ++j) {
      const int truth = placed.JointIndex(names[j]);
      if (truth < 0 || !placed.is_tracked(f, truth)) continue;
      const double e = (body.positions[j] - placed.position(f, truth)).norm();
      acc->error_sum[names[j]] += e;
      acc->error_count[names[j]] += 1;
    }
    auto p = [&](const char* name) { return placed.position(f, placed.JointIndex(name)); };
    auto q = [&](int index) { return body.positions[static_cast<size_t>(index)]; };
    for (const auto& [s, e, ts, te] : {std::tuple{"ShoulderLeft", "ElbowLeft", 5, 6},
                                       std::tuple{"ShoulderRight", "ElbowRight", 8, 9}}) {
      const double truth = ElevationDeg(p("SpineBase"), p("SpineShoulder"), p(s), p(e));
      const double est = ElevationDeg(q(0), q(2), q(ts), q(te));
      acc->elevation_sum += std::abs(truth - est);
      ++acc->elevation_count;
    }
  }
}

void Print(const char* title, const Accuracy& acc) {
  std::printf("%s: %d frames, %d tracked\n", title, acc.frames, acc.tracked);
  for (const char* joint : {"SpineBase", "SpineShoulder", "Head", "ShoulderLeft", "ShoulderRight",
                            "ElbowLeft", "ElbowRight", "WristLeft", "WristRight"}) {
    std::printf("  %-14s mean error %.1f cm\n", joint, acc.Mean(joint) * 100.0);
  }
  std::printf("  shoulder elevation mean error %.2f deg\n", acc.MeanElevation());
}

// No recording on its own may lose a wrist either: the hardest, IRDS forward elevation with the
// hands joined in front of the body, reaches 4.3 cm.
void ExpectNoWristFarOff(const char* file, const Accuracy& acc) {
  EXPECT_LT(acc.Mean("WristLeft"), 0.06) << file;
  EXPECT_LT(acc.Mean("WristRight"), 0.06) << file;
}

TEST(DepthTracker, TracksRealRecordingsRenderedWithKinectNoise) {
  Accuracy acc;
  for (const char* file : {"uiprmd_m07_s01_e01_correct.csv", "uiprmd_m10_s01_e02_correct.csv",
                           "irds_215_shoulder-flexion-right_01_correct.csv",
                           "irds_215_shoulder-forward-elevation_01_correct.csv"}) {
    Accuracy one;
    Evaluate(file, 0, 3, &one);
    Print(file, one);
    ExpectNoWristFarOff(file, one);
    acc.Add(one);
  }
  Accuracy kimore;
  Evaluate("kimore_es1_p1.csv", 60, 4, &kimore);
  Print("kimore_es1_p1.csv (60 frames)", kimore);
  ExpectNoWristFarOff("kimore_es1_p1.csv", kimore);
  acc.Add(kimore);
  Print("depth tracker, 320x240, Kinect noise", acc);
  // The goals: <= 3 cm mean error per arm joint and <= 5 degrees of shoulder elevation.
  // The bounds sit a little above what the tracker reaches (shoulders 1.7-2.3 cm, elbows
  // 2.3-2.4 cm, wrists 1.9-2.7 cm, elevation 2.5 degrees), so that a regression fails.
  EXPECT_EQ(acc.tracked, acc.frames);
  EXPECT_LT(acc.Mean("Head"), 0.02);
  for (const char* joint :
       {"ShoulderLeft", "ShoulderRight", "ElbowLeft", "ElbowRight", "WristLeft", "WristRight"}) {
    EXPECT_LT(acc.Mean(joint), 0.03) << joint;
  }
  EXPECT_LT(acc.MeanElevation(), 3.5);
}

// A person who walks out of view and comes back is found again within a second.
TEST(DepthTracker, RecoversWithinOneSecondAfterLeavingAndReentering) {
  auto stream =
      motion::ReadSkeletonStreamCsvFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
  ASSERT_TRUE(stream.ok());
  const motion::SkeletonStream placed = PlaceBeforeSensor(*stream);
  DepthSynthesisOptions options;
  const auto images = SynthesizeDepth(placed, options);
  DepthTracker tracker;
  // 20 frames in view, 15 frames empty (only the room), then in view again.
  std::mt19937 rng(9);
  int first_tracked_after = -1;
  for (int f = 0; f < 60; ++f) {
    const bool away = f >= 20 && f < 35;
    DepthImage image = images[static_cast<size_t>(f)];
    if (away) {
      image = RenderDepth({}, options.scene, options.intrinsics, image.timestamp_us);
      ApplyKinectNoise(options.noise, &rng, &image);
    }
    const DepthTrackedBody body = tracker.Track(image);
    if (away) {
      EXPECT_FALSE(body.tracked) << "frame " << f;
      continue;
    }
    if (f >= 35 && body.tracked && first_tracked_after < 0) {
      // Recovered: head and shoulders back within 5 cm, wrists within 10 cm (the person comes
      // back with the right arm overhead and moving fast).
      bool near = true;
      for (const size_t j : {4u, 5u, 7u, 8u, 10u}) {
        const int truth = placed.JointIndex(kDepthTrackerJoints[j]);
        const double e = (body.positions[j] - placed.position(f, truth)).norm();
        near = near && e < (j == 7u || j == 10u ? 0.10 : 0.05);
      }
      if (near) first_tracked_after = f;
    }
  }
  ASSERT_GE(first_tracked_after, 35);
  EXPECT_LE(first_tracked_after - 35, 30) << "frames to recover at 30 fps";
  std::printf("recovered %d frames after re-entering\n", first_tracked_after - 35);
}

TEST(DepthTracker, EmptyAndHoleOnlyFramesTrackNobody) {
  DepthTracker tracker;
  DepthIntrinsics k;
  EXPECT_FALSE(tracker.Track(DepthImage::Empty(k)).tracked);
  DepthImage wall = RenderDepth({}, DepthScene{}, k, 0);
  EXPECT_FALSE(tracker.Track(wall).tracked);
}

}  // namespace
}  // namespace vt::vision
