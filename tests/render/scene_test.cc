// Tests of the GL-free scene description: figures from skeletons and tracked joints, the framing
// camera and the layouts of the two figures.
#include "render/scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "motion/forward_kinematics.h"
#include "motion/kinect_joints.h"
#include "motion/motion_file.h"
#include "render/camera.h"
#include "render/figure_builder.h"
#include "render/layout.h"
#include "test_support.h"

namespace vt::render {
namespace {

using Eigen::Vector3d;

// A standing person `height_m` tall, built in code with Kinect v2 joint names plus the fitted
// skeleton's zero-length collar joints and a 5 mm End-Site-like leaf above the head. It faces the
// sensor (-z), 2.5 m in front of it: the person's left is -x.
motion::Skeleton HumanoidSkeleton(double height_m) {
  const double h = height_m;
  motion::RawSkeleton raw;
  motion::RawJoint& pelvis = raw.roots.emplace_back();
  pelvis.name = "SpineBase";
  pelvis.offset = {0, 0.53 * h, 2.5};
  auto add = [](motion::RawJoint& parent, std::string name, Vector3d offset) -> motion::RawJoint& {
    motion::RawJoint& child = parent.children.emplace_back();
    child.name = std::move(name);
    child.offset = offset;
    return child;
  };
  motion::RawJoint& spine_mid = add(pelvis, "SpineMid", {0, 0.12 * h, 0});
  motion::RawJoint& spine_shoulder = add(spine_mid, "SpineShoulder", {0, 0.14 * h, 0});
  motion::RawJoint& neck = add(spine_shoulder, "Neck", {0, 0.04 * h, 0});
  motion::RawJoint& head = add(neck, "Head", {0, 0.06 * h, 0});
  add(head, "HeadTop", {0, 0.005, 0});
  for (const bool left : {true, false}) {
    const double side = left ? -1.0 : 1.0;
    const std::string s = left ? "Left" : "Right";
    motion::RawJoint& clavicle = add(spine_shoulder, "Clavicle" + s, Vector3d::Zero());
    motion::RawJoint& shoulder = add(clavicle, "Shoulder" + s, {side * 0.11 * h, -0.02 * h, 0});
    motion::RawJoint& elbow = add(shoulder, "Elbow" + s, {0, -0.17 * h, 0});
    motion::RawJoint& wrist = add(elbow, "Wrist" + s, {0, -0.15 * h, 0});
    add(wrist, "Hand" + s, {0, -0.05 * h, 0});
    motion::RawJoint& hip = add(pelvis, "Hip" + s, {side * 0.055 * h, -0.03 * h, 0});
    motion::RawJoint& knee = add(hip, "Knee" + s, {0, -0.24 * h, 0});
    motion::RawJoint& ankle = add(knee, "Ankle" + s, {0, -0.24 * h, 0});
    add(ankle, "Foot" + s, {0, -0.02 * h, -0.07 * h});
  }
  return motion::BuildSkeleton(raw).value();
}

// The humanoid's model pose, its left arm raised overhead (abducted 170 degrees) if asked.
motion::ModelPose HumanoidPose(const motion::Skeleton& skeleton, bool raise_left_arm) {
  motion::LocalPose local;
  local.Resize(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) local.translations[j] = skeleton.rest_offset(j);
  if (raise_left_arm) {
    // The arm hangs along -y; turning it -170 degrees about z (the facing axis) lifts it up and
    // slightly out to the person's left (-x).
    local.rotations[skeleton.Find("ShoulderLeft")] =
        Eigen::Quaterniond(Eigen::AngleAxisd(-170.0 * std::numbers::pi / 180.0, Vector3d::UnitZ()));
  }
  motion::ModelPose model;
  motion::LocalToModel(skeleton, local, &model);
  return model;
}

// The tracked-joint form of the humanoid: its Kinect-named joints, all tracked.
struct TrackedFrame {
  std::vector<std::string> names;
  std::vector<Vector3d> positions;
  std::vector<uint8_t> tracked;
};

TrackedFrame HumanoidTracked(const motion::Skeleton& skeleton, const motion::ModelPose& pose) {
  TrackedFrame frame;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (motion::KinectJointIndex(skeleton.name(j)) < 0) continue;
    frame.names.push_back(skeleton.name(j));
    frame.positions.push_back(pose.positions[j]);
    frame.tracked.push_back(1);
  }
  return frame;
}

FigureDrawable TrackedFigure(const TrackedFrame& frame, Rgba colour = kPatientRed) {
  return BuildFigureFromStream(frame.names, frame.positions, frame.tracked, colour);
}

// The figure index of the joint at `position`, or -1.
int FigureJointAt(const FigureDrawable& figure, const Vector3d& position) {
  for (size_t i = 0; i < figure.joints.size(); ++i) {
    if ((figure.joints[i] - position).norm() < 1e-9) return static_cast<int>(i);
  }
  return -1;
}

bool HasBone(const FigureDrawable& figure, int parent, int child) {
  for (const auto& [a, b] : figure.bones) {
    if (a == parent && b == child) return true;
  }
  return false;
}

// Every joint centre and every sphere's extreme left/right/top/bottom point projects inside
// [margin, 1 - margin] of the screen.
::testing::AssertionResult InsideMargin(const Camera& camera, const FigureDrawable& figure,
                                        double margin) {
  for (size_t j = 0; j < figure.joints.size(); ++j) {
    const double r = figure.joint_radius_m[j];
    for (const Vector3d& offset : {Vector3d(0, 0, 0), Vector3d(r, 0, 0), Vector3d(-r, 0, 0),
                                   Vector3d(0, r, 0), Vector3d(0, -r, 0)}) {
      const Eigen::Vector2d screen = camera.ProjectToScreen(figure.joints[j] + offset);
      const double tolerance = 1e-9;
      if (!(screen.x() >= margin - tolerance && screen.x() <= 1 - margin + tolerance &&
            screen.y() >= margin - tolerance && screen.y() <= 1 - margin + tolerance)) {
        return ::testing::AssertionFailure()
               << "joint " << j << " at (" << (figure.joints[j] + offset).transpose()
               << ") projects to (" << screen.transpose() << "), outside [" << margin << ", "
               << 1 - margin << "]";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// The smallest and largest screen coordinates of the figures' joint centres, per axis.
Eigen::AlignedBox2d ScreenBounds(const Camera& camera, const std::vector<FigureDrawable>& figures) {
  Eigen::AlignedBox2d box;
  for (const FigureDrawable& figure : figures) {
    for (const Vector3d& joint : figure.joints) box.extend(camera.ProjectToScreen(joint));
  }
  return box;
}

constexpr double kAspect169 = 16.0 / 9.0;

TEST(FigureBuilder, BonesFollowSkeletonParentsAndSkipZeroLengthOnes) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const motion::ModelPose pose = HumanoidPose(skeleton, false);
  const FigureDrawable figure = BuildFigure(skeleton, pose, kTherapistBlue);

  // The two collar joints (zero offset) and the 5 mm head leaf are left out.
  EXPECT_EQ(figure.joints.size(), static_cast<size_t>(skeleton.joint_count() - 3));
  ASSERT_EQ(figure.joint_radius_m.size(), figure.joints.size());
  // A tree: one bone per joint but the root, none of zero length.
  EXPECT_EQ(figure.bones.size(), figure.joints.size() - 1);
  for (const auto& [parent, child] : figure.bones) {
    EXPECT_GT((figure.joints[child] - figure.joints[parent]).norm(), 0.01);
  }
  // Every kept joint's bone runs to its skeleton parent, or past a collar to the spine.
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int child = FigureJointAt(figure, pose.positions[j]);
    const std::string& name = skeleton.name(j);
    if (name.starts_with("Clavicle") || name == "HeadTop" || name == "SpineBase") continue;
    ASSERT_GE(child, 0) << name;
    int parent_joint = skeleton.parent(j);
    if (skeleton.name(parent_joint).starts_with("Clavicle")) {
      parent_joint = skeleton.parent(parent_joint);
    }
    const int parent = FigureJointAt(figure, pose.positions[parent_joint]);
    EXPECT_TRUE(HasBone(figure, parent, child)) << name << " from " << skeleton.name(parent_joint);
  }
  EXPECT_EQ(figure.pelvis, FigureJointAt(figure, pose.positions[skeleton.Find("SpineBase")]));
  EXPECT_EQ(figure.colour.b, kTherapistBlue.b);
}

TEST(FigureBuilder, RadiiFollowJointRoles) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const motion::ModelPose pose = HumanoidPose(skeleton, false);
  const FigureDrawable figure = BuildFigure(skeleton, pose, kTherapistBlue);
  auto radius_of = [&](std::string_view name) {
    return figure.joint_radius_m[FigureJointAt(figure, pose.positions[skeleton.Find(name)])];
  };
  EXPECT_NEAR(radius_of("Head"), 0.1, 0.02);
  EXPECT_GT(radius_of("Head"), radius_of("WristLeft"));
  EXPECT_GT(radius_of("SpineMid"), radius_of("ShoulderLeft"));
  EXPECT_GT(radius_of("SpineShoulder"), radius_of("ElbowRight"));
  for (const char* limb : {"ShoulderLeft", "ElbowLeft", "WristLeft", "KneeRight"}) {
    EXPECT_GE(radius_of(limb), 0.035) << limb;
    EXPECT_LE(radius_of(limb), 0.06) << limb;
  }
  // The same roles size the tracked figure.
  const FigureDrawable tracked = TrackedFigure(HumanoidTracked(skeleton, pose));
  EXPECT_EQ(tracked.joint_radius_m[FigureJointAt(tracked, pose.positions[skeleton.Find("Head")])],
            radius_of("Head"));
}

TEST(FigureBuilder, StreamFigureLeavesOutUntrackedJointsAndTheirBones) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const motion::ModelPose pose = HumanoidPose(skeleton, false);
  TrackedFrame frame = HumanoidTracked(skeleton, pose);
  ASSERT_EQ(frame.names.size(), 21u);  // Kinect joints of the fixture (no tips or thumbs)
  const FigureDrawable all = TrackedFigure(frame);
  EXPECT_EQ(all.joints.size(), 21u);
  EXPECT_EQ(all.bones.size(), 20u);

  int elbow_column = -1;
  for (size_t c = 0; c < frame.names.size(); ++c) {
    if (frame.names[c] == "ElbowLeft") elbow_column = static_cast<int>(c);
  }
  ASSERT_GE(elbow_column, 0);
  frame.tracked[elbow_column] = 0;
  const Vector3d elbow = frame.positions[elbow_column];
  const FigureDrawable figure = TrackedFigure(frame);
  EXPECT_EQ(figure.joints.size(), 20u);
  EXPECT_EQ(FigureJointAt(figure, elbow), -1);
  // Neither ShoulderLeft-ElbowLeft nor ElbowLeft-WristLeft is drawn; the wrist floats alone.
  EXPECT_EQ(figure.bones.size(), 18u);
  const int wrist = FigureJointAt(figure, pose.positions[skeleton.Find("WristLeft")]);
  ASSERT_GE(wrist, 0);
  for (const auto& [parent, child] : figure.bones) EXPECT_NE(child, wrist);
  EXPECT_EQ(figure.pelvis, FigureJointAt(figure, pose.positions[skeleton.Find("SpineBase")]));
}

TEST(FigureBuilder, StreamFrameOfSkeletonStream) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const TrackedFrame frame = HumanoidTracked(skeleton, HumanoidPose(skeleton, false));
  motion::SkeletonStream stream;
  stream.joint_names = frame.names;
  std::vector<uint8_t> untracked(frame.names.size(), 0);
  stream.AppendFrame(0.0, frame.positions, untracked);
  stream.AppendFrame(1.0 / 30, frame.positions, frame.tracked);
  EXPECT_TRUE(BuildFigureFromStream(stream, 0, kPatientRed).joints.empty());
  EXPECT_EQ(BuildFigureFromStream(stream, 1, kPatientRed).joints.size(), frame.names.size());
}

TEST(Camera, MatricesAgreeWithProjectToScreen) {
  Camera camera;
  camera.eye = {0.4, 1.6, -0.3};
  camera.target = {-0.2, 0.9, 2.7};
  camera.up = Vector3d(0.1, 1.0, 0.05).normalized();
  camera.vertical_fov_deg = 47.0;
  camera.aspect = kAspect169;
  camera.near_m = 0.2;
  camera.far_m = 15.0;
  const Eigen::Matrix4d clip_from_world = camera.Projection() * camera.View();
  for (const Vector3d& point :
       {Vector3d(0, 1, 2.5), Vector3d(-0.7, 0.1, 3.1), Vector3d(0.9, 2.0, 1.8), camera.target}) {
    const Eigen::Vector4d clip = clip_from_world * point.homogeneous();
    ASSERT_GT(clip.w(), 0.0);
    const Vector3d ndc = clip.head<3>() / clip.w();
    const Eigen::Vector2d expected((ndc.x() + 1) / 2, (1 - ndc.y()) / 2);
    EXPECT_LT((camera.ProjectToScreen(point) - expected).norm(), 1e-12) << point.transpose();
    EXPECT_GT(ndc.z(), -1.0);
    EXPECT_LT(ndc.z(), 1.0);
  }
  // The target is the middle of the screen; the near and far planes map to depth -1 and +1.
  EXPECT_LT((camera.ProjectToScreen(camera.target) - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-12);
  const Vector3d forward = (camera.target - camera.eye).normalized();
  for (const auto& [distance, depth] : {std::pair{camera.near_m, -1.0}, {camera.far_m, 1.0}}) {
    const Eigen::Vector4d clip = clip_from_world * (camera.eye + distance * forward).homogeneous();
    EXPECT_NEAR(clip.z() / clip.w(), depth, 1e-9);
  }
  // Behind the eye there is no screen position.
  EXPECT_TRUE(camera.ProjectToScreen(camera.eye - forward).hasNaN());
}

TEST(Camera, FramingLooksAlongPlusZWithSensorLeftOnScreenLeft) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const std::vector<FigureDrawable> figures = {
      BuildFigure(skeleton, HumanoidPose(skeleton, false), kTherapistBlue)};
  const Camera camera = FrameFigures(figures, kAspect169);
  EXPECT_TRUE(test::Near((camera.target - camera.eye).normalized(), Vector3d::UnitZ(), 1e-12));
  EXPECT_LT(camera.eye.z(), FigureBounds(figures[0]).min().z());
  EXPECT_LT(camera.near_m, FigureBounds(figures[0]).min().z() - camera.eye.z());
  EXPECT_GT(camera.far_m, FigureBounds(figures[0]).max().z() - camera.eye.z());
  EXPECT_LT(camera.ProjectToScreen(camera.target + Vector3d(0.3, 0, 0)).x(), 0.5);
  EXPECT_DOUBLE_EQ(camera.aspect, kAspect169);
}

struct FramingCase {
  double height_m;
  FigureLayout layout;
};

class FramingTest : public ::testing::TestWithParam<FramingCase> {};

TEST_P(FramingTest, EveryJointOfBothFiguresProjectsInsideTheMargin) {
  const auto [height_m, layout] = GetParam();
  const motion::Skeleton skeleton = HumanoidSkeleton(height_m);
  const motion::ModelPose raised = HumanoidPose(skeleton, true);
  FigureDrawable therapist = BuildFigure(skeleton, raised, kTherapistBlue);
  // The patient stands somewhere else in the sensor's view, arm down.
  TrackedFrame frame = HumanoidTracked(skeleton, HumanoidPose(skeleton, false));
  for (Vector3d& position : frame.positions) position += Vector3d(0.6, 0.05, -0.4);
  FigureDrawable patient = TrackedFigure(frame);
  PlaceFigures(layout, &therapist, &patient);

  const std::vector<FigureDrawable> figures = {therapist, patient};
  const FramingOptions options;
  const Camera camera = FrameFigures(figures, kAspect169, options);
  EXPECT_TRUE(InsideMargin(camera, therapist, options.margin));
  EXPECT_TRUE(InsideMargin(camera, patient, options.margin));
  // Tight: the figures fill most of the screen in height or in width.
  const Eigen::Vector2d extent = ScreenBounds(camera, figures).sizes();
  EXPECT_GT(std::max(extent.x(), extent.y()), 0.7) << extent.transpose();
}

INSTANTIATE_TEST_SUITE_P(ChildAndAdult, FramingTest,
                         ::testing::Values(FramingCase{1.2, FigureLayout::kSideBySide},
                                           FramingCase{1.2, FigureLayout::kSuperimposed},
                                           FramingCase{2.0, FigureLayout::kSideBySide},
                                           FramingCase{2.0, FigureLayout::kSuperimposed}),
                         [](const ::testing::TestParamInfo<FramingCase>& param_info) {
                           return std::string(param_info.param.height_m < 1.5 ? "Child" : "Adult") +
                                  (param_info.param.layout == FigureLayout::kSideBySide
                                       ? "SideBySide"
                                       : "Superimposed");
                         });

TEST(Camera, RaisedWristProjectsAboveTheHead) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.75);
  const motion::ModelPose pose = HumanoidPose(skeleton, true);
  const std::vector<FigureDrawable> figures = {BuildFigure(skeleton, pose, kTherapistBlue)};
  const Camera camera = FrameFigures(figures, kAspect169);
  const Eigen::Vector2d wrist = camera.ProjectToScreen(pose.positions[skeleton.Find("WristLeft")]);
  const Eigen::Vector2d head = camera.ProjectToScreen(pose.positions[skeleton.Find("Head")]);
  EXPECT_LT(wrist.y(), head.y());
  // The hanging right wrist stays below the head.
  EXPECT_GT(camera.ProjectToScreen(pose.positions[skeleton.Find("WristRight")]).y(), head.y());
}

TEST(Layout, SideBySidePutsTherapistLeftOfPatientOnTheSameFloor) {
  const motion::Skeleton adult = HumanoidSkeleton(1.8);
  const motion::Skeleton child = HumanoidSkeleton(1.2);
  FigureDrawable therapist = BuildFigure(adult, HumanoidPose(adult, false), kTherapistBlue);
  TrackedFrame frame = HumanoidTracked(child, HumanoidPose(child, true));
  // Tracked to the therapist's left on screen and higher: the layout must swap and lower it.
  for (Vector3d& position : frame.positions) position += Vector3d(1.5, 0.2, 0.3);
  FigureDrawable patient = TrackedFigure(frame);
  const FigureDrawable therapist_before = therapist;
  const Vector3d patient_pelvis_before = patient.joints[patient.pelvis];

  const FigurePlacement placement = PlaceFigures(FigureLayout::kSideBySide, &therapist, &patient);
  EXPECT_EQ(therapist.joints, therapist_before.joints);
  EXPECT_TRUE(test::Near(patient.joints[patient.pelvis],
                         patient_pelvis_before + placement.patient_offset, 1e-12));

  const Eigen::AlignedBox3d therapist_box = FigureBounds(therapist);
  const Eigen::AlignedBox3d patient_box = FigureBounds(patient);
  EXPECT_NEAR(therapist_box.min().x() - patient_box.max().x(), kSideBySideGapM, 1e-9);
  EXPECT_NEAR(therapist_box.min().y(), patient_box.min().y(), 1e-9);
  EXPECT_NEAR(therapist_box.center().z(), patient_box.center().z(), 1e-9);

  const Camera camera = FrameFigures({therapist, patient}, kAspect169);
  const Eigen::AlignedBox2d therapist_screen = ScreenBounds(camera, {therapist});
  const Eigen::AlignedBox2d patient_screen = ScreenBounds(camera, {patient});
  EXPECT_LT(therapist_screen.max().x(), patient_screen.min().x());
  EXPECT_LT(therapist_screen.max().x(), 0.5);
  EXPECT_GT(patient_screen.min().x(), 0.5);
}

TEST(Layout, SuperimposedPutsThePatientsPelvisOnTheTherapists) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.7);
  FigureDrawable therapist = BuildFigure(skeleton, HumanoidPose(skeleton, true), kTherapistBlue);
  TrackedFrame frame = HumanoidTracked(skeleton, HumanoidPose(skeleton, false));
  for (Vector3d& position : frame.positions) position += Vector3d(-0.8, 0.1, 0.5);
  FigureDrawable patient = TrackedFigure(frame);
  PlaceFigures(FigureLayout::kSuperimposed, &therapist, &patient);
  EXPECT_TRUE(
      test::Near(patient.joints[patient.pelvis], therapist.joints[therapist.pelvis], 1e-12));
}

TEST(Layout, SuperimposedWithoutAPelvisAlignsTheMeansOfTheJoints) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.7);
  const motion::ModelPose pose = HumanoidPose(skeleton, false);
  FigureDrawable therapist = BuildFigure(skeleton, pose, kTherapistBlue);
  TrackedFrame frame = HumanoidTracked(skeleton, pose);
  for (size_t c = 0; c < frame.names.size(); ++c) {
    frame.positions[c] += Vector3d(0.4, 0, 0);
    if (frame.names[c] == "SpineBase") frame.tracked[c] = 0;  // the pelvis was lost
  }
  FigureDrawable patient = TrackedFigure(frame);
  ASSERT_EQ(patient.pelvis, -1);
  PlaceFigures(FigureLayout::kSuperimposed, &therapist, &patient);
  auto mean = [](const FigureDrawable& figure) {
    Vector3d sum = Vector3d::Zero();
    for (const Vector3d& joint : figure.joints) sum += joint;
    return Vector3d(sum / static_cast<double>(figure.joints.size()));
  };
  EXPECT_TRUE(test::Near(mean(patient), mean(therapist), 1e-12));
}

TEST(Layout, AnEmptyFigureIsNotMoved) {
  const motion::Skeleton skeleton = HumanoidSkeleton(1.7);
  FigureDrawable therapist = BuildFigure(skeleton, HumanoidPose(skeleton, false), kTherapistBlue);
  FigureDrawable patient;
  const FigurePlacement placement = PlaceFigures(FigureLayout::kSideBySide, &therapist, &patient);
  EXPECT_TRUE(test::Near(placement.patient_offset, Vector3d::Zero(), 0.0));
  EXPECT_TRUE(patient.joints.empty());
  const Camera camera = FrameFigures({patient}, 1.5);  // nothing to frame: the default camera
  EXPECT_TRUE(test::Near(camera.eye, Camera().eye, 0.0));
  EXPECT_DOUBLE_EQ(camera.aspect, 1.5);
}

// A real recording: UI-PRMD movement 7 (shoulder abduction), fitted to a skeleton on reading.
TEST(RecordedTherapist, ApexFrameFigureIsFramedWithItsRaisedArm) {
  auto file = motion::ReadMotionFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
  ASSERT_TRUE(file.ok()) << file.error().Message();
  const motion::Skeleton& skeleton = file->document.skeleton;
  const motion::Clip& clip = file->document.clip;
  constexpr int kApexFrame = 34;
  ASSERT_GT(clip.frame_count(), kApexFrame);
  motion::LocalPose local;
  clip.FramePose(kApexFrame, &local);
  motion::ModelPose pose;
  motion::LocalToModel(skeleton, local, &pose);

  const FigureDrawable therapist = BuildFigure(skeleton, pose, kTherapistBlue);
  // The fitted skeleton's two zero-length collar joints are not drawn.
  EXPECT_EQ(therapist.joints.size(), static_cast<size_t>(skeleton.joint_count() - 2));
  EXPECT_EQ(therapist.bones.size(), therapist.joints.size() - 1);
  for (const auto& [parent, child] : therapist.bones) {
    EXPECT_GT((therapist.joints[child] - therapist.joints[parent]).norm(), 1e-6);
  }

  const FramingOptions options;
  const Camera camera = FrameFigures({therapist}, kAspect169, options);
  EXPECT_TRUE(InsideMargin(camera, therapist, options.margin));
  EXPECT_GT(ScreenBounds(camera, {therapist}).sizes().y(), 0.6);

  // At the apex of the abduction one wrist is raised above the shoulders' line on screen.
  const double shoulder_y =
      std::min(camera.ProjectToScreen(pose.positions[skeleton.Find("ShoulderLeft")]).y(),
               camera.ProjectToScreen(pose.positions[skeleton.Find("ShoulderRight")]).y());
  const double wrist_y =
      std::min(camera.ProjectToScreen(pose.positions[skeleton.Find("WristLeft")]).y(),
               camera.ProjectToScreen(pose.positions[skeleton.Find("WristRight")]).y());
  EXPECT_LT(wrist_y, shoulder_y);

  // The patient's tracked joints of the same frame, superimposed, are framed too.
  ASSERT_TRUE(file->stream.has_value());
  FigureDrawable patient = BuildFigureFromStream(*file->stream, kApexFrame, kPatientRed);
  FigureDrawable therapist_copy = therapist;
  PlaceFigures(FigureLayout::kSideBySide, &therapist_copy, &patient);
  const Camera both = FrameFigures({therapist_copy, patient}, kAspect169, options);
  EXPECT_TRUE(InsideMargin(both, therapist_copy, options.margin));
  EXPECT_TRUE(InsideMargin(both, patient, options.margin));
}

}  // namespace
}  // namespace vt::render
