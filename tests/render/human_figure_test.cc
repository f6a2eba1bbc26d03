// The human avatars through the GL renderer on each back end (issue #20): reference images of
// the exercise and recording screens with human bodies, and checks of what the pixels mean: the
// therapist's raised hand shows above the head line and a lowered one does not, the patient's
// avatar covers the tracked wrist and follows it when it moves, the therapist wears blue and the
// patient red-orange where their chests are.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motion/kinect_joints.h"
#include "render/avatar.h"
#include "render/exercise_scene.h"
#include "render/recording_scene.h"
#include "render/renderer.h"
#include "render_fixtures.h"
#include "test_paths.h"
#include "vision/body_pose.h"

namespace vt::render {
namespace {

using test_fixtures::ExerciseTick;
using test_fixtures::FrameOf;
using test_fixtures::MakeTick;
using test_fixtures::MatchesReference;

constexpr int kReferenceWidth = 320;
constexpr int kReferenceHeight = 180;
constexpr int kCheckWidth = 1280;
constexpr int kCheckHeight = 720;

Avatar Load(std::string_view name, const AvatarLook& look) {
  auto avatar = Avatar::LoadNamed(test::ConfigDir() + "/bodies", name, look);
  if (!avatar) {
    ADD_FAILURE() << avatar.error().Message();
    throw std::runtime_error(avatar.error().Message());
  }
  return std::move(*avatar);
}

// A pixel that is not the background (the figures' colours all differ from it by more).
bool IsFigure(const uint8_t* p) {
  const int r = static_cast<int>(std::lround(kCalmBackground.r * 255));
  const int g = static_cast<int>(std::lround(kCalmBackground.g * 255));
  const int b = static_cast<int>(std::lround(kCalmBackground.b * 255));
  return std::abs(p[0] - r) + std::abs(p[1] - g) + std::abs(p[2] - b) > 60;
}
bool IsTherapistBlue(const uint8_t* p) { return p[2] > p[0] + 40 && p[2] > p[1] + 15; }
bool IsPatientTop(const uint8_t* p) { return p[0] > p[1] + 60 && p[0] > p[2] + 70; }
// The marker skin of the follow test: pure green, shaded.
bool IsMarkerGreen(const uint8_t* p) { return p[1] > p[0] + 60 && p[1] > p[2] + 60; }

using test_fixtures::Count;

Eigen::Vector2d ToPixel(const Camera& camera, const Eigen::Vector3d& point, const Image& image) {
  return test_fixtures::ToPixelF(camera, point, image);
}

// Pixels passing `test` within `radius` pixels of `centre`.
template <typename Test>
int CountNear(const Image& image, const Eigen::Vector2d& centre, double radius, Test test) {
  int count = 0;
  for (int y = static_cast<int>(centre.y() - radius); y <= centre.y() + radius; ++y) {
    for (int x = static_cast<int>(centre.x() - radius); x <= centre.x() + radius; ++x) {
      if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
      if ((Eigen::Vector2d(x + 0.5, y + 0.5) - centre).norm() > radius) continue;
      if (test(image.Pixel(x, y))) ++count;
    }
  }
  return count;
}

class HumanFigureTest : public test_fixtures::BackEndTest {
 protected:
  Avatar therapist_ = Load("female_average", TherapistLook(SkinTone::kMediumLight));
  Avatar patient_ = Load("male_average", PatientLook(SkinTone::kMedium));
};

TEST_P(HumanFigureTest, ScreensMatchTheirReferenceImages) {
  Renderer renderer = MakeRenderer(kReferenceWidth, kReferenceHeight);
  const double aspect = static_cast<double>(kReferenceWidth) / kReferenceHeight;
  const ExerciseTick apex = MakeTick(test_fixtures::kApexFrame, 20, true);
  ExerciseFrame side = FrameOf(apex, true, FigureLayout::kSideBySide);
  side.therapist_avatar = &therapist_;
  side.patient_avatar = &patient_;
  EXPECT_TRUE(MatchesReference(DrawScene(&renderer, BuildExerciseScene(side, aspect)),
                               "human_apex_side_by_side"));
  const ExerciseTick super = MakeTick(test_fixtures::kApexFrame, 25, true);
  ExerciseFrame over = FrameOf(super, true, FigureLayout::kSuperimposed);
  over.therapist_avatar = &therapist_;
  over.patient_avatar = &patient_;
  EXPECT_TRUE(MatchesReference(DrawScene(&renderer, BuildExerciseScene(over, aspect)),
                               "human_apex_superimposed"));
  const ExerciseTick rest = MakeTick(test_fixtures::kRestFrame, test_fixtures::kRestFrame, false);
  RecordingFrame recording;
  recording.title = "Recording";
  recording.detail = "Press START to finish";
  recording.joint_names = rest.names;
  recording.positions = rest.positions;
  recording.tracked = rest.tracked;
  recording.avatar = &therapist_;
  EXPECT_TRUE(MatchesReference(DrawScene(&renderer, BuildRecordingScene(recording, aspect)),
                               "human_recording"));
}

// The therapist alone with one arm straight up, then with both arms down: above the top of the
// head, only the raised hand shows.
TEST_P(HumanFigureTest, TheTherapistsRaisedHandIsAboveTheHeadLine) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  const motion::Skeleton& skeleton = test_fixtures::AbductionRecording().skeleton();
  for (const bool raised : {true, false}) {
    SCOPED_TRACE(raised ? "raised" : "lowered");
    ExerciseTick tick = MakeTick(test_fixtures::kRestFrame, 0, false);
    auto& p = tick.pose.positions;
    const Eigen::Vector3d shoulder = p[skeleton.Find("ShoulderRight")];
    if (raised) {
      for (const auto& [name, height] :
           {std::pair{"ElbowRight", 0.29}, {"WristRight", 0.55}, {"HandRight", 0.63}}) {
        const int joint = skeleton.Find(name);
        if (joint >= 0) p[static_cast<size_t>(joint)] = shoulder + Eigen::Vector3d(0, height, 0);
      }
    }
    ExerciseFrame inputs = FrameOf(tick, false, FigureLayout::kSideBySide);
    inputs.patient_joint_names = {};
    inputs.patient_positions = {};
    inputs.patient_tracked = {};
    inputs.therapist_avatar = &therapist_;
    const Scene scene = BuildExerciseScene(inputs, static_cast<double>(kCheckWidth) / kCheckHeight);
    ASSERT_TRUE(scene.figures.front().body.has_value());
    const Image image = DrawScene(&renderer, scene);
    // The head line: the skull's top, a head's height (0.24 m) over the Head joint's base of the
    // neck... measured on the image itself: the highest figure pixel in the head's columns.
    const Eigen::Vector2d head = ToPixel(scene.camera, p[skeleton.Find("Head")], image);
    const int head_half_width = static_cast<int>(0.03 * kCheckHeight);
    int head_top = image.height;
    for (int y = 0; y < image.height && head_top == image.height; ++y) {
      if (Count(image, static_cast<int>(head.x()) - head_half_width / 3, y,
                static_cast<int>(head.x()) + head_half_width / 3, y + 1, IsFigure) > 0) {
        head_top = y;
      }
    }
    ASSERT_LT(head_top, static_cast<int>(head.y())) << "no head drawn above the Head joint";
    const int above =
        Count(image, 0, 0, static_cast<int>(head.x()) - head_half_width, head_top - 2, IsFigure) +
        Count(image, static_cast<int>(head.x()) + head_half_width, 0, image.width, head_top - 2,
              IsFigure);
    if (raised) {
      EXPECT_GT(above, 400) << "the raised hand above the head line";
    } else {
      EXPECT_EQ(above, 0) << "nothing above the head with the arms down";
    }
  }
}

// The patient's avatar (in a marker-green skin): its wrist projects within 5 px of the tracked
// wrist and its skin is drawn there; when the tracked forearm swings 15 cm, the avatar's hand
// goes with it and the old place is empty.
TEST_P(HumanFigureTest, ThePatientsAvatarFollowsTheTrackedWrist) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  AvatarLook marker = PatientLook(SkinTone::kMedium);
  marker.skin = {0.1f, 0.9f, 0.1f, 1.0f};
  Avatar patient = Load("male_thin", marker);
  const ExerciseTick tick = MakeTick(test_fixtures::kApexFrame, test_fixtures::kApexFrame, false);
  const int wrist = motion::KinectJointIndex("Wrist" + tick.side);
  int wrist_column = -1;
  for (size_t j = 0; j < tick.names.size(); ++j) {
    if (tick.names[j] == "Wrist" + tick.side) wrist_column = static_cast<int>(j);
  }
  ASSERT_GE(wrist, 0);
  ASSERT_GE(wrist_column, 0);
  int base_column = -1;
  for (size_t j = 0; j < tick.names.size(); ++j) {
    if (tick.names[j] == "SpineBase") base_column = static_cast<int>(j);
  }
  ASSERT_GE(base_column, 0);
  const Eigen::Vector3d tracked_wrist = tick.positions[static_cast<size_t>(wrist_column)];
  // The forearm swings 15 cm toward the body's midline, across its own direction, so the old
  // wrist's place is left empty.
  const double inward =
      tick.positions[static_cast<size_t>(base_column)].x() > tracked_wrist.x() ? 1.0 : -1.0;
  const Eigen::Vector3d swing(inward * 0.15, 0.0, 0.0);
  Camera camera;  // the first frame's, kept: a moved hand must not move the view
  for (const bool moved : {false, true}) {
    SCOPED_TRACE(moved ? "moved" : "as tracked");
    ExerciseTick shown = tick;
    if (moved) {
      for (size_t j = 0; j < shown.names.size(); ++j) {
        if (shown.names[j] == "Wrist" + tick.side || shown.names[j] == "Hand" + tick.side ||
            shown.names[j] == "HandTip" + tick.side || shown.names[j] == "Thumb" + tick.side) {
          shown.positions[j] += swing;
        }
      }
    }
    ExerciseFrame inputs = FrameOf(shown, false, FigureLayout::kSideBySide);
    inputs.therapist_avatar = &therapist_;
    inputs.patient_avatar = &patient;
    Scene scene = BuildExerciseScene(inputs, static_cast<double>(kCheckWidth) / kCheckHeight);
    if (moved) scene.camera = camera;
    camera = scene.camera;
    ASSERT_EQ(scene.figures.size(), 2u);
    const FigureDrawable& figure = scene.figures[1];
    ASSERT_TRUE(figure.body.has_value());
    // Where the layout moved the patient: its pelvis figure joint against the tracked SpineBase.
    ASSERT_GE(figure.pelvis, 0);
    const Eigen::Vector3d offset = figure.joints[static_cast<size_t>(figure.pelvis)] -
                                   shown.positions[static_cast<size_t>(base_column)];
    const Image image = DrawScene(&renderer, scene);
    const Eigen::Vector2d wrist_px =
        ToPixel(scene.camera, shown.positions[static_cast<size_t>(wrist_column)] + offset, image);
    // The avatar's own wrist, carried by the bones the GPU skins with, projects within 5 px of
    // the tracked one, and its skin is drawn there.
    const auto avatar_wrist = patient.KinectJointsOf(*figure.body)[static_cast<size_t>(wrist)];
    ASSERT_TRUE(avatar_wrist.has_value());
    EXPECT_LT((ToPixel(scene.camera, *avatar_wrist, image) - wrist_px).norm(), 5.0);
    EXPECT_GT(CountNear(image, wrist_px, 5.0, IsMarkerGreen), 10)
        << "no avatar skin within 5 px of the tracked wrist at " << wrist_px.transpose();
    if (moved) {
      const Eigen::Vector2d old_px = ToPixel(scene.camera, tracked_wrist + offset, image);
      ASSERT_GT((wrist_px - old_px).norm(), 25.0);
      EXPECT_EQ(CountNear(image, old_px, 5.0, IsMarkerGreen), 0)
          << "the hand stayed where the wrist was, at " << old_px.transpose();
    }
  }
}

TEST_P(HumanFigureTest, TheTherapistWearsBlueAndThePatientRedOrange) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  const ExerciseTick tick = MakeTick(test_fixtures::kApexFrame, 20, false);
  ExerciseFrame inputs = FrameOf(tick, false, FigureLayout::kSideBySide);
  inputs.therapist_avatar = &therapist_;
  inputs.patient_avatar = &patient_;
  const Scene scene = BuildExerciseScene(inputs, static_cast<double>(kCheckWidth) / kCheckHeight);
  const Image image = DrawScene(&renderer, scene);
  for (size_t f = 0; f < 2; ++f) {
    const FigureDrawable& figure = scene.figures[f];
    // The chest: between the pelvis and the figure's top joint, a third of the way up.
    ASSERT_GE(figure.pelvis, 0);
    const Eigen::AlignedBox3d box = FigureBounds(figure);
    const Eigen::Vector3d pelvis = figure.joints[static_cast<size_t>(figure.pelvis)];
    const Eigen::Vector3d chest(pelvis.x(), pelvis.y() + 0.35 * (box.max().y() - pelvis.y()),
                                pelvis.z());
    const Eigen::Vector2d px = ToPixel(scene.camera, chest, image);
    const int blue = CountNear(image, px, 6.0, IsTherapistBlue);
    const int red = CountNear(image, px, 6.0, IsPatientTop);
    if (f == 0) {
      EXPECT_GT(blue, 90) << "therapist's chest at " << px.transpose();
      EXPECT_EQ(red, 0);
    } else {
      EXPECT_GT(red, 90) << "patient's chest at " << px.transpose();
      EXPECT_EQ(blue, 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BackEnds, HumanFigureTest,
                         ::testing::Values(GlBackend::kEglSurfaceless, GlBackend::kEglDevice,
                                           GlBackend::kOsMesa),
                         test_fixtures::BackEndTestName);

}  // namespace
}  // namespace vt::render
