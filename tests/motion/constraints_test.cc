#include "motion/constraints.h"

#include <gtest/gtest.h>

#include "motion/exercise_analysis.h"
#include "motion/motion_file.h"
#include "motion/resample.h"
#include "synthetic_exercise.h"
#include "test_support.h"

namespace vt::motion {
namespace {

TEST(FitBoneCloud, MeasuresSigmaAndPlaneOfAKnownCloud) {
  const auto ex = test::MakeAbduction();
  const int shoulder = ex.skeleton.Find("ShoulderRight");
  const BoneCloudFit fit =
      FitBoneCloud(ex.skeleton, ex.clip, shoulder, 0, ex.clip.frame_count() - 1, {});
  EXPECT_EQ(ex.skeleton.name(fit.point.child), "ElbowRight");
  EXPECT_EQ(ex.skeleton.name(fit.point.reference), "ClavicleRight");
  EXPECT_GT(fit.point.deviation_m, 0.05);  // the elbow sweeps a quarter circle
  EXPECT_TRUE(fit.plane_valid);
  EXPECT_NEAR(fit.plane.deviation_m, 0.0, 1e-9);
  EXPECT_NEAR(fit.plane.eigenvalues(2), 0.0, 1e-12);
  EXPECT_GT(fit.plane.eigenvalues(0), fit.plane.eigenvalues(1));
}

// Synthetic constraint violations: a bent, wobbling elbow (point constraint violated) and an
// arm swinging out of its plane; aligned at 0, 50 and 100 %.
class ConstraintAlignment : public ::testing::Test {
 protected:
  void SetUp() override {
    ex_ = test::MakeAbduction(30, 0.5, 1.0, 1.0, 1.0, 0.15);
    // Swing the upper arm forward and back a little: out of the frontal plane.
    const int shoulder = ex_.skeleton.Find("ShoulderRight");
    for (int f = 0; f < ex_.clip.frame_count(); ++f) {
      ex_.clip.rotation(f, shoulder) = Eigen::Quaterniond(Eigen::AngleAxisd(
                                           0.12 * std::sin(f * 0.3), Eigen::Vector3d::UnitY())) *
                                       ex_.clip.rotation(f, shoulder);
    }
    const int last = ex_.clip.frame_count() - 1;
    elbow_point_ =
        FitBoneCloud(ex_.skeleton, ex_.clip, ex_.skeleton.Find("ElbowRight"), 0, last, {}).point;
    shoulder_plane_ = FitBoneCloud(ex_.skeleton, ex_.clip, shoulder, 0, last, {}).plane;
  }
  test::SyntheticExercise ex_;
  Constraint elbow_point_, shoulder_plane_;
};

TEST_F(ConstraintAlignment, ZeroPercentLeavesTheMotionUnchanged) {
  const Clip out = AlignConstraints(ex_.clip, {elbow_point_, shoulder_plane_}, 0);
  for (int f = 0; f < out.frame_count(); ++f) {
    for (int j = 0; j < out.joint_count(); ++j) {
      EXPECT_TRUE(test::Near(out.rotation(f, j), ex_.clip.rotation(f, j), 0.0));
    }
  }
}

TEST_F(ConstraintAlignment, HundredPercentMeetsTheConstraintsWithinAMillimetre) {
  const double before_point = MeasureConstraintDeviation(ex_.clip, elbow_point_);
  const double before_plane = MeasureConstraintDeviation(ex_.clip, shoulder_plane_);
  EXPECT_GT(before_point, 0.01);
  EXPECT_GT(before_plane, 0.01);
  const Clip out = AlignConstraints(ex_.clip, {elbow_point_, shoulder_plane_}, 100);
  EXPECT_LE(MeasureConstraintDeviation(out, elbow_point_), 0.001);
  EXPECT_LE(MeasureConstraintDeviation(out, shoulder_plane_), 0.001);
}

TEST_F(ConstraintAlignment, FiftyPercentLiesBetween) {
  const Clip out = AlignConstraints(ex_.clip, {elbow_point_, shoulder_plane_}, 50);
  for (const Constraint& c : {elbow_point_, shoulder_plane_}) {
    const double before = MeasureConstraintDeviation(ex_.clip, c);
    const double half = MeasureConstraintDeviation(out, c);
    EXPECT_LT(half, 0.75 * before);
    EXPECT_GT(half, 0.25 * before);
  }
}

TEST_F(ConstraintAlignment, KeepsTheTwistAboutTheBone) {
  const int elbow = ex_.skeleton.Find("ElbowRight");
  const Clip out = AlignConstraints(ex_.clip, {elbow_point_}, 100);
  // The correction is the smallest rotation that moves the bone: the part of the rotation about
  // the bone's own axis is unchanged.
  const Eigen::Vector3d bone =
      ex_.skeleton.rest_offset(ex_.skeleton.Find("WristRight")).normalized();
  for (int f = 0; f < out.frame_count(); ++f) {
    const Eigen::Quaterniond q0 = ex_.clip.rotation(f, elbow), q1 = out.rotation(f, elbow);
    const Eigen::Vector3d side0 = q0 * Eigen::Vector3d::UnitY(),
                          side1 = q1 * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d axis0 = q0 * bone, axis1 = q1 * bone;
    // The side axis relative to the bone: transported by the minimal rotation it matches.
    const Eigen::Vector3d moved = Eigen::Quaterniond::FromTwoVectors(axis0, axis1) * side0;
    EXPECT_TRUE(test::Near(moved, side1, 1e-9)) << "frame " << f;
  }
}

// A real recording: the constraints detected on it, enforced at 100 %, hold within 1 mm.
TEST(ConstraintAlignmentOnRealData, EnforcesTheDetectedConstraints) {
  for (const char* name :
       {"uiprmd_m07_s01_e01_correct.csv", "irds_215_shoulder-flexion-left_03_correct.csv",
        "wmft_s01_healthy_task03.csv"}) {
    auto file = ReadMotionFile(test::SharedData(name));
    ASSERT_TRUE(file.ok());
    const Clip clip =
        ResampleAtTimes(file->document.clip, file->frame_times, file->document.clip.fps());
    auto analysis = AnalyzeExercise(file->document.skeleton, clip);
    ASSERT_TRUE(analysis.ok());
    const auto constraints = WholeMotionConstraints(*analysis);
    ASSERT_FALSE(constraints.empty()) << name;
    const Clip out = AlignConstraints(clip, constraints, 100);
    for (const Constraint& c : constraints) {
      EXPECT_LE(MeasureConstraintDeviation(out, c), 0.001) << name;
    }
  }
}

}  // namespace
}  // namespace vt::motion
