#include "motion/stream_fitting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "motion/fit_quality.h"
#include "motion/forward_kinematics.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::motion {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// A person 2.2 m from the sensor, facing it (their left is the sensor's right, -x), raising the
// right arm sideways over `frames` frames while bending the elbow from 0 to 60 degrees and back.
SkeletonStream SyntheticAbduction(int frames) {
  SkeletonStream s;
  s.joint_names = {"SpineBase", "SpineMid",  "Neck",          "Head",       "ShoulderLeft",
                   "ElbowLeft", "WristLeft", "ShoulderRight", "ElbowRight", "WristRight",
                   "HipLeft",   "KneeLeft",  "HipRight",      "KneeRight",  "SpineShoulder"};
  s.metadata = {{"fps", "30"}};
  const Vector3d left(-1, 0, 0), up(0, 1, 0), toward_sensor(0, 0, -1);
  for (int f = 0; f < frames; ++f) {
    const double u = static_cast<double>(f) / (frames - 1);
    const double raise = kPi * 0.5 * std::sin(kPi * u);  // 0 -> 90 deg -> 0
    const double bend = kPi / 3 * std::sin(kPi * u);
    const Vector3d base(0.05, 0.95, 2.2);
    const Vector3d mid = base + 0.25 * up;
    const Vector3d chest = mid + 0.25 * up;
    const Vector3d neck = chest + 0.08 * up;
    const Vector3d head = neck + 0.15 * up;
    const Vector3d shoulder_l = chest + 0.18 * left - 0.03 * up;
    const Vector3d shoulder_r = chest - 0.18 * left - 0.03 * up;
    // Upper arm in the frontal plane, from hanging down toward the person's right side.
    const Vector3d upper_r = std::cos(raise) * -up + std::sin(raise) * -left;
    // The forearm bends forward (toward the sensor) out of the frontal plane.
    const Vector3d fore_r = std::cos(bend) * upper_r + std::sin(bend) * toward_sensor;
    const Vector3d elbow_r = shoulder_r + 0.27 * upper_r;
    const Vector3d wrist_r = elbow_r + 0.24 * fore_r;
    const Vector3d elbow_l = shoulder_l - 0.27 * up;
    const Vector3d wrist_l = elbow_l + 0.24 * (-up * std::cos(0.3) + toward_sensor * std::sin(0.3));
    const Vector3d hip_l = base + 0.09 * left - 0.05 * up, hip_r = base - 0.09 * left - 0.05 * up;
    s.AppendFrame(f / 30.0,
                  {base, mid, neck, head, shoulder_l, elbow_l, wrist_l, shoulder_r, elbow_r,
                   wrist_r, hip_l, hip_l - 0.42 * up, hip_r, hip_r - 0.42 * up, chest},
                  std::vector<uint8_t>(15, 1));
  }
  return s;
}

TEST(FitSkeletonToStream, RejectsEmptyAndTorsolessStreams) {
  SkeletonStream empty;
  empty.joint_names = {"SpineBase"};
  auto result = FitSkeletonToStream(empty);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().reason, "the stream has no frames");

  SkeletonStream arms;
  arms.joint_names = {"ElbowLeft", "WristLeft"};
  arms.AppendFrame(0, {Vector3d(0, 1, 2), Vector3d(0, 0.8, 2)}, {1, 1});
  result = FitSkeletonToStream(arms);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().reason.find("no torso joint"), std::string::npos);
}

TEST(FitSkeletonToStream, BuildsKinectTopologyWithCollarJoints) {
  auto fit = FitSkeletonToStream(SyntheticAbduction(30));
  ASSERT_TRUE(fit.ok()) << fit.error().Message();
  const Skeleton& s = fit->skeleton;
  EXPECT_EQ(s.name(0), "SpineBase");
  ASSERT_GE(s.Find("ClavicleRight"), 0);
  EXPECT_EQ(s.parent(s.Find("ClavicleRight")), s.Find("SpineShoulder"));
  EXPECT_EQ(s.parent(s.Find("ShoulderRight")), s.Find("ClavicleRight"));
  EXPECT_EQ(s.parent(s.Find("ElbowRight")), s.Find("ShoulderRight"));
  EXPECT_TRUE(s.rest_offset(s.Find("ClavicleRight")).isZero());
  // Rest pose: a T-pose, the left arm along +x, the right along -x.
  EXPECT_GT(s.rest_offset(s.Find("ElbowLeft")).x(), 0.26);
  EXPECT_LT(s.rest_offset(s.Find("ElbowRight")).x(), -0.26);
  EXPECT_NEAR(s.rest_offset(s.Find("WristRight")).norm(), 0.24, 1e-9);
  EXPECT_EQ(fit->clip.frame_count(), 30);
  EXPECT_DOUBLE_EQ(fit->clip.fps(), 30.0);
}

TEST(FitSkeletonToStream, ReproducesRigidMotionExactly) {
  const SkeletonStream stream = SyntheticAbduction(60);
  auto fit = FitSkeletonToStream(stream);
  ASSERT_TRUE(fit.ok());
  const auto model = ClipModelPositions(fit->skeleton, fit->clip);
  const int n = fit->skeleton.joint_count();
  for (int f = 0; f < stream.frame_count(); ++f) {
    for (int j = 0; j < n; ++j) {
      const int column = fit->stream_joint[j];
      if (column < 0) continue;
      EXPECT_TRUE(test::Near(model[f * n + j], stream.position(f, column), 1e-6))
          << fit->skeleton.name(j) << " frame " << f;
    }
  }
  const FitQuality quality = MeasureFitQuality(stream, *fit);
  EXPECT_LT(quality.MeanBoneAngleDeg(), 1e-6);
  EXPECT_LT(quality.mean_wrist_error_m, 1e-6);
}

TEST(FitSkeletonToStream, ElbowTurnsAboutItsHingeAndTwistIsContinuous) {
  const SkeletonStream stream = SyntheticAbduction(90);
  auto fit = FitSkeletonToStream(stream);
  ASSERT_TRUE(fit.ok());
  const int shoulder = fit->skeleton.Find("ShoulderRight");
  const int elbow = fit->skeleton.Find("ElbowRight");
  for (int f = 0; f < fit->clip.frame_count(); ++f) {
    // The elbow's local rotation is about the hinge axis (local y) only.
    const Eigen::AngleAxisd hinge(fit->clip.rotation(f, elbow));
    if (hinge.angle() > 1e-3) {
      EXPECT_NEAR(std::abs(hinge.axis().y()), 1.0, 1e-6) << "frame " << f;
    }
    // The upper arm's rotation changes smoothly, also through the straight-elbow frames at
    // the start and end, where its twist is carried.
    if (f > 0) {
      EXPECT_LT(
          fit->clip.rotation(f, shoulder).angularDistance(fit->clip.rotation(f - 1, shoulder)),
          4.0 * kPi / 180)
          << "frame " << f;
    }
  }
}

TEST(FillUntrackedJoints, InterpolatesInTimeAndHoldsAtTheEnds) {
  SkeletonStream s;
  s.joint_names = {"SpineBase"};
  s.AppendFrame(0.0, {Vector3d(9, 9, 9)}, {0});
  s.AppendFrame(0.1, {Vector3d(0, 0, 0)}, {1});
  s.AppendFrame(0.2, {Vector3d(9, 9, 9)}, {0});
  s.AppendFrame(0.4, {Vector3d(3, 0, 0)}, {1});
  s.AppendFrame(0.5, {Vector3d(9, 9, 9)}, {0});
  const SkeletonStream filled = FillUntrackedJoints(s);
  for (int f = 0; f < 5; ++f) EXPECT_TRUE(filled.is_tracked(f, 0));
  EXPECT_TRUE(test::Near(filled.position(0, 0), {0, 0, 0}, 1e-12));
  EXPECT_TRUE(test::Near(filled.position(2, 0), {1, 0, 0}, 1e-12));  // a third of the way
  EXPECT_TRUE(test::Near(filled.position(4, 0), {3, 0, 0}, 1e-12));
}

TEST(FillUntrackedJoints, LeavesNeverTrackedJointsUntracked) {
  SkeletonStream s;
  s.joint_names = {"SpineBase", "Head"};
  s.AppendFrame(0.0, {Vector3d(0, 1, 2), Vector3d::Zero()}, {1, 0});
  s.AppendFrame(0.1, {Vector3d(0, 1, 2), Vector3d::Zero()}, {1, 0});
  const SkeletonStream filled = FillUntrackedJoints(s);
  EXPECT_FALSE(filled.is_tracked(0, 1));
  EXPECT_FALSE(filled.is_tracked(1, 1));
}

// The foundation issue's accuracy figure on every real Kinect recording in ../shared/data:
// mean angle between fitted and observed upper-arm and forearm directions <= 1 degree, and mean
// wrist position error <= 2 cm.
TEST(FitSkeletonToStream, FitsEveryRealKinectRecording) {
  const auto files = test::SharedKinectRecordings();
  ASSERT_EQ(files.size(), 77u);
  struct Totals {
    int files = 0;
    double worst_angle = 0, wrist = 0, worst_wrist = 0, arm_lengths = 0, shoulder = 0;
  };
  std::map<std::string, Totals> datasets;
  for (const std::string& file : files) {
    auto stream = ReadSkeletonStreamCsvFile(file);
    ASSERT_TRUE(stream.ok()) << stream.error().Message();
    auto fit = FitSkeletonToStream(*stream);
    ASSERT_TRUE(fit.ok()) << file << ": " << fit.error().Message();
    const FitQuality q = MeasureFitQuality(*stream, *fit);
    ASSERT_EQ(q.bones.size(), 4u) << file;
    const std::string name = std::filesystem::path(file).filename().string();
    Totals& t = datasets[name.substr(0, name.find('_'))];
    for (const auto& bone : q.bones) {
      EXPECT_LE(bone.mean_deg, 1.0) << file << " " << bone.bone;
      t.worst_angle = std::max(t.worst_angle, bone.mean_deg);
    }
    EXPECT_LE(q.mean_wrist_error_m, 0.02) << file;
    ++t.files;
    t.wrist += q.mean_wrist_error_m;
    t.worst_wrist = std::max(t.worst_wrist, q.mean_wrist_error_m);
    t.arm_lengths += q.mean_wrist_error_from_arm_lengths_m;
    t.shoulder += q.mean_shoulder_error_m;
  }
  for (const auto& [dataset, t] : datasets) {
    std::printf(
        "%-7s %2d files: bone angle worst mean %.4f deg; wrist error mean %.1f mm (worst file "
        "%.1f mm); arm-length changes alone %.1f mm; shoulder error %.1f mm\n",
        dataset.c_str(), t.files, t.worst_angle, 1000 * t.wrist / t.files, 1000 * t.worst_wrist,
        1000 * t.arm_lengths / t.files, 1000 * t.shoulder / t.files);
  }
}

}  // namespace
}  // namespace vt::motion
