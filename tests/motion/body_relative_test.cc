#include "motion/body_relative.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::motion {
namespace {

constexpr double kTolerance = 1e-12;

// The joints the body axes use, in metres, in whatever frame the test places them.
struct UpperBody {
  Eigen::Vector3d spine_base, shoulder_left, elbow_left, wrist_left, shoulder_right, elbow_right,
      wrist_right;
};

// A person in their own frame (x: their left, y: up, z: forward; metres; origin between the
// feet): shoulders 0.36 m apart at 1.45 m, upper arm 0.30 m, forearm 0.25 m. The left arm hangs
// straight down; the right arm is raised forward to shoulder height.
UpperBody PersonInOwnFrame() {
  UpperBody body;
  body.spine_base = {0.0, 0.95, 0.0};
  body.shoulder_left = {0.18, 1.45, 0.0};
  body.elbow_left = {0.18, 1.15, 0.0};
  body.wrist_left = {0.18, 0.90, 0.0};
  body.shoulder_right = {-0.18, 1.45, 0.0};
  body.elbow_right = {-0.18, 1.45, 0.30};
  body.wrist_right = {-0.18, 1.45, 0.55};
  return body;
}
constexpr double kArmLengthM = 0.55;

// Applies p -> scale * rotation * p + translation to every joint.
UpperBody Transformed(const UpperBody& body, const Eigen::Matrix3d& rotation,
                      const Eigen::Vector3d& translation, double scale = 1.0) {
  const auto apply = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return scale * (rotation * p) + translation;
  };
  return {apply(body.spine_base), apply(body.shoulder_left),  apply(body.elbow_left),
          apply(body.wrist_left), apply(body.shoulder_right), apply(body.elbow_right),
          apply(body.wrist_right)};
}

Eigen::Matrix3d RotationAboutVertical(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Person frame to sensor frame for a person facing the sensor 2.5 m away: their left is the
// sensor's right (-x), forward is toward the sensor (-z); a half turn about the vertical.
const Eigen::Matrix3d kFacingSensor = RotationAboutVertical(std::numbers::pi);
const Eigen::Vector3d kPersonPosition(0.1, -1.2, 2.5);

UpperBody PersonFacingSensor() {
  return Transformed(PersonInOwnFrame(), kFacingSensor, kPersonPosition);
}

std::optional<BodyAxes> AxesOf(const UpperBody& body) {
  const double arm_length_m =
      0.5 * (ArmLength(body.shoulder_left, body.elbow_left, body.wrist_left) +
             ArmLength(body.shoulder_right, body.elbow_right, body.wrist_right));
  return BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, body.spine_base, arm_length_m);
}

// Body-relative wrists and elbows: left ones relative to the left shoulder, right to the right.
std::vector<Eigen::Vector3d> BodyRelativeArms(const UpperBody& body) {
  const std::optional<BodyAxes> axes = AxesOf(body);
  if (!axes) return {};
  return {ToBodyRelative(*axes, body.elbow_left, body.shoulder_left),
          ToBodyRelative(*axes, body.wrist_left, body.shoulder_left),
          ToBodyRelative(*axes, body.elbow_right, body.shoulder_right),
          ToBodyRelative(*axes, body.wrist_right, body.shoulder_right)};
}

::testing::AssertionResult IsRotation(const Eigen::Matrix3d& m) {
  const double orthogonality = (m.transpose() * m - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-12) {
    return ::testing::AssertionFailure() << "not orthonormal: |M^T M - I| = " << orthogonality;
  }
  if (std::abs(m.determinant() - 1.0) > 1e-12) {
    return ::testing::AssertionFailure() << "determinant " << m.determinant();
  }
  return ::testing::AssertionSuccess();
}

TEST(BodyFrame, DegenerateInputsGiveNothing) {
  const UpperBody body = PersonFacingSensor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Valid first, so the rejections below are due to the one changed input.
  EXPECT_TRUE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, body.spine_base, 0.55));
  // Shoulders coincide.
  EXPECT_FALSE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_left, body.spine_base, 0.55));
  // Spine point at the mid-shoulder point.
  const Eigen::Vector3d mid_shoulder = 0.5 * (body.shoulder_left + body.shoulder_right);
  EXPECT_FALSE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, mid_shoulder, 0.55));
  // Shoulder line parallel to the spine: nothing left once orthogonalised.
  const Eigen::Vector3d above(0.0, 0.2, 0.0);
  EXPECT_FALSE(BodyAxesFromJoints(mid_shoulder + above, mid_shoulder - above,
                                  mid_shoulder - 3.0 * above, 0.55));
  // Arm length not positive or not finite.
  EXPECT_FALSE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, body.spine_base, 0.0));
  EXPECT_FALSE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, body.spine_base, -1.0));
  EXPECT_FALSE(BodyAxesFromJoints(body.shoulder_left, body.shoulder_right, body.spine_base, nan));
  // A joint not finite.
  EXPECT_FALSE(BodyAxesFromJoints(Eigen::Vector3d(nan, 0.0, 0.0), body.shoulder_right,
                                  body.spine_base, 0.55));
}

TEST(BodyFrame, PersonFacingSensorHasForwardTowardSensor) {
  const UpperBody body = PersonFacingSensor();
  const std::optional<BodyAxes> axes = AxesOf(body);
  ASSERT_TRUE(axes);
  EXPECT_TRUE(IsRotation(axes->axes));
  EXPECT_TRUE(test::Near(axes->axes.col(0), Eigen::Vector3d(-1, 0, 0), kTolerance));  // left
  EXPECT_TRUE(test::Near(axes->axes.col(1), Eigen::Vector3d(0, 1, 0), kTolerance));   // up
  EXPECT_TRUE(test::Near(axes->axes.col(2), Eigen::Vector3d(0, 0, -1), kTolerance));  // forward
  EXPECT_TRUE(
      test::Near(axes->origin, 0.5 * (body.shoulder_left + body.shoulder_right), kTolerance));
  EXPECT_NEAR(axes->scale_m, kArmLengthM, kTolerance);
}

TEST(BodyFrame, PersonTurnedNinetyDegreesHasForwardToTheSensorsRight) {
  // A quarter turn to the person's left from facing the sensor: forward becomes the sensor's
  // right (-x), left points away from the sensor (+z).
  const UpperBody body =
      Transformed(PersonInOwnFrame(), RotationAboutVertical(std::numbers::pi / 2) * kFacingSensor,
                  kPersonPosition);
  const std::optional<BodyAxes> axes = AxesOf(body);
  ASSERT_TRUE(axes);
  EXPECT_TRUE(IsRotation(axes->axes));
  EXPECT_TRUE(test::Near(axes->axes.col(0), Eigen::Vector3d(0, 0, 1), kTolerance));
  EXPECT_TRUE(test::Near(axes->axes.col(1), Eigen::Vector3d(0, 1, 0), kTolerance));
  EXPECT_TRUE(test::Near(axes->axes.col(2), Eigen::Vector3d(-1, 0, 0), kTolerance));
}

TEST(BodyFrame, LeftIsOrthogonalisedAgainstUp) {
  // One shoulder higher than the other: up stays along the spine, left is tilted back into the
  // plane orthogonal to it.
  UpperBody body = PersonFacingSensor();
  body.shoulder_left.y() += 0.05;
  const std::optional<BodyAxes> axes = AxesOf(body);
  ASSERT_TRUE(axes);
  EXPECT_TRUE(IsRotation(axes->axes));
  const Eigen::Vector3d up =
      (0.5 * (body.shoulder_left + body.shoulder_right) - body.spine_base).normalized();
  EXPECT_TRUE(test::Near(axes->axes.col(1), up, kTolerance));
  EXPECT_NEAR(axes->axes.col(0).dot(up), 0.0, kTolerance);
  EXPECT_LT(axes->axes.col(0).x(), 0.0);  // still toward the person's left (-x)
}

TEST(BodyFrameRelative, ArmsInArmLengthsAlongBodyAxes) {
  const std::vector<Eigen::Vector3d> arms = BodyRelativeArms(PersonFacingSensor());
  ASSERT_EQ(arms.size(), 4u);
  // Left arm hanging: elbow 0.30 / 0.55 below the shoulder, wrist one arm length below.
  EXPECT_TRUE(test::Near(arms[0], Eigen::Vector3d(0, -0.30 / kArmLengthM, 0), kTolerance));
  EXPECT_TRUE(test::Near(arms[1], Eigen::Vector3d(0, -1, 0), kTolerance));
  // Right arm raised forward: the wrist one arm length in front of the shoulder.
  EXPECT_TRUE(test::Near(arms[3], Eigen::Vector3d(0, 0, 1), kTolerance));
}

TEST(BodyFrameRelative, InvariantToTranslationRotationAboutVerticalAndUniformScale) {
  const std::vector<Eigen::Vector3d> reference = BodyRelativeArms(PersonFacingSensor());
  ASSERT_EQ(reference.size(), 4u);
  struct Placement {
    std::string name;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    double scale;
  };
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const std::vector<Placement> placements = {
      {"translated", identity, Eigen::Vector3d(0.7, 0.3, 1.1), 1.0},
      {"rotated 37 degrees about the vertical",
       RotationAboutVertical(37.0 * std::numbers::pi / 180), Eigen::Vector3d::Zero(), 1.0},
      {"scaled to a child", identity, Eigen::Vector3d::Zero(), 0.7},
      {"scaled to a tall adult", identity, Eigen::Vector3d::Zero(), 1.2},
      {"all three", RotationAboutVertical(-2.0), Eigen::Vector3d(-0.4, 0.2, 0.9), 1.15},
  };
  for (const Placement& placement : placements) {
    SCOPED_TRACE(placement.name);
    // Moved in the sensor frame, about the sensor's origin.
    const UpperBody moved = Transformed(PersonFacingSensor(), placement.rotation,
                                        placement.translation, placement.scale);
    const std::vector<Eigen::Vector3d> arms = BodyRelativeArms(moved);
    ASSERT_EQ(arms.size(), reference.size());
    for (size_t i = 0; i < arms.size(); ++i) {
      EXPECT_TRUE(test::Near(arms[i], reference[i], 1e-12)) << "point " << i;
    }
  }
}

TEST(BodyFrameRelative, MirrorNegatesOnlyLeftAndIsItsOwnInverse) {
  const Eigen::Vector3d p(0.3, -0.4, 0.5);
  EXPECT_TRUE(test::Near(MirrorLeftRight(p), Eigen::Vector3d(-0.3, -0.4, 0.5), 0.0));
  EXPECT_TRUE(test::Near(MirrorLeftRight(MirrorLeftRight(p)), p, 0.0));
}

TEST(BodyFrameRelative, MirroredTherapistLeftArmMatchesPatientRightArm) {
  // The therapist raises the left arm sideways to shoulder height; the patient, copying as in a
  // mirror, raises the right arm sideways. Different sizes and places, same movement.
  UpperBody therapist = PersonInOwnFrame();
  therapist.elbow_left = therapist.shoulder_left + Eigen::Vector3d(0.30, 0, 0);
  therapist.wrist_left = therapist.shoulder_left + Eigen::Vector3d(0.55, 0, 0);
  UpperBody patient = PersonInOwnFrame();
  patient.elbow_right = patient.shoulder_right + Eigen::Vector3d(-0.30, 0, 0);
  patient.wrist_right = patient.shoulder_right + Eigen::Vector3d(-0.55, 0, 0);
  therapist = Transformed(therapist, kFacingSensor, kPersonPosition);
  patient = Transformed(patient, RotationAboutVertical(0.3) * kFacingSensor,
                        Eigen::Vector3d(-0.5, -1.0, 3.0), 0.9);

  const std::optional<BodyAxes> therapist_axes = AxesOf(therapist);
  const std::optional<BodyAxes> patient_axes = AxesOf(patient);
  ASSERT_TRUE(therapist_axes);
  ASSERT_TRUE(patient_axes);
  const Eigen::Vector3d therapist_wrist =
      ToBodyRelative(*therapist_axes, therapist.wrist_left, therapist.shoulder_left);
  const Eigen::Vector3d patient_wrist =
      ToBodyRelative(*patient_axes, patient.wrist_right, patient.shoulder_right);
  EXPECT_TRUE(test::Near(therapist_wrist, Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(test::Near(MirrorLeftRight(therapist_wrist), patient_wrist, 1e-12));
  EXPECT_FALSE(test::Near(therapist_wrist, patient_wrist, 0.5));
}

// A one-frame Kinect-named stream of `body`, every joint tracked, plus SpineMid halfway up.
SkeletonStream StreamOf(const UpperBody& body) {
  SkeletonStream stream;
  stream.joint_names = {"SpineBase", "SpineMid",      "ShoulderLeft", "ElbowLeft",
                        "WristLeft", "ShoulderRight", "ElbowRight",   "WristRight"};
  const Eigen::Vector3d spine_mid =
      0.5 * (body.spine_base + 0.5 * (body.shoulder_left + body.shoulder_right));
  stream.AppendFrame(0.0,
                     {body.spine_base, spine_mid, body.shoulder_left, body.elbow_left,
                      body.wrist_left, body.shoulder_right, body.elbow_right, body.wrist_right},
                     std::vector<uint8_t>(8, 1));
  return stream;
}

TEST(BodyFrame, FromStreamFrameUsesKinectJoints) {
  const UpperBody body = PersonFacingSensor();
  SkeletonStream stream = StreamOf(body);
  const std::optional<BodyAxes> from_stream = BodyAxesFromStreamFrame(stream, 0);
  const std::optional<BodyAxes> from_joints = AxesOf(body);
  ASSERT_TRUE(from_stream);
  ASSERT_TRUE(from_joints);
  EXPECT_TRUE(from_stream->axes.isApprox(from_joints->axes, 1e-12));
  EXPECT_TRUE(test::Near(from_stream->origin, from_joints->origin, 1e-12));
  EXPECT_NEAR(from_stream->scale_m, kArmLengthM, 1e-12);

  // SpineBase untracked: SpineMid serves, same axes (it lies on the same spine line).
  stream.tracked[0] = 0;
  const std::optional<BodyAxes> from_spine_mid = BodyAxesFromStreamFrame(stream, 0);
  ASSERT_TRUE(from_spine_mid);
  EXPECT_TRUE(from_spine_mid->axes.isApprox(from_joints->axes, 1e-12));

  // A shoulder untracked: nothing.
  stream.tracked[2] = 0;
  EXPECT_FALSE(BodyAxesFromStreamFrame(stream, 0));
}

}  // namespace
}  // namespace vt::motion
