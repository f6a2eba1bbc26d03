#include "motion/range_of_motion.h"

#include <gtest/gtest.h>

namespace vt::motion {
namespace {

ArmPose UpperArm(Side side, const Eigen::Vector3d& direction) {
  ArmPose arm;
  arm.side = side;
  arm.elbow = 0.5 * direction.normalized();
  arm.wrist = direction.normalized();
  return arm;
}

TEST(MeasureShoulder, ElevationFromHangingToOverhead) {
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {0, -1, 0})).elevation_deg, 0, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {-1, 0, 0})).elevation_deg, 90, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {0, 1, 0})).elevation_deg, 180, 1e-9);
}

TEST(MeasureShoulder, PlaneOfElevationIsTheSameForBothSides) {
  // Body axes: x the person's left, y up, z forward. The right arm's outward is -x.
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {-1, 0, 0})).plane_deg, 0, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kLeft, {1, 0, 0})).plane_deg, 0, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {0, 0, 1})).plane_deg, 90, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kLeft, {1, 0, 1})).plane_deg, 45, 1e-9);
  EXPECT_NEAR(MeasureShoulder(UpperArm(Side::kRight, {0, 0, -1})).plane_deg, -90, 1e-9);
}

TEST(ElevationPlaneName, NamesTheClinicalPlanes) {
  EXPECT_EQ(ElevationPlaneName(0), "abduction");
  EXPECT_EQ(ElevationPlaneName(40), "scaption");
  EXPECT_EQ(ElevationPlaneName(90), "flexion");
  EXPECT_EQ(ElevationPlaneName(-45), "extension");
}

TEST(RangeOfMotionTracker, KeepsThePeakElevationAndItsPlane) {
  RangeOfMotionTracker rom;
  EXPECT_TRUE(rom.empty());
  rom.Add(UpperArm(Side::kRight, {0, -1, 0}));
  rom.Add(UpperArm(Side::kRight, {0, 1, 1}));  // 135°, forward
  rom.Add(UpperArm(Side::kRight, {-1, 0, 0}));
  EXPECT_NEAR(rom.peak().elevation_deg, 135, 1e-9);
  EXPECT_NEAR(rom.peak().plane_deg, 90, 1e-9);
}

}  // namespace
}  // namespace vt::motion
