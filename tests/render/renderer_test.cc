// The GL renderer on each back end: reference images of poses and status screens, and checks of
// what the pixels mean (the therapist is blue where the therapist is, a raised arm shows above
// the shoulders, text is there).
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/exercise_scene.h"
#include "render/gl_context.h"
#include "render/status_scene.h"
#include "render_fixtures.h"

namespace vt::render {
namespace {

using test_fixtures::ExerciseTick;
using test_fixtures::FrameOf;
using test_fixtures::MakeTick;
using test_fixtures::MatchesReference;

// Reference images are stored small (the repository keeps them); semantic checks run at a
// size where a limb is many pixels wide.
constexpr int kReferenceWidth = 320;
constexpr int kReferenceHeight = 180;
constexpr int kCheckWidth = 640;
constexpr int kCheckHeight = 360;

bool IsTherapistBlue(const uint8_t* p) { return p[2] > p[0] + 40 && p[2] > p[1] + 15; }
bool IsPatientRed(const uint8_t* p) { return p[0] > p[1] + 50 && p[0] > p[2] + 50; }
bool IsCorrectionGreen(const uint8_t* p) { return p[1] > p[0] + 40 && p[1] > p[2] + 30; }
bool IsAmber(const uint8_t* p) {
  return p[0] > 180 && p[1] > 110 && p[2] < 120 && p[0] > p[2] + 90;
}
bool IsInk(const uint8_t* p) { return p[0] < 90 && p[1] < 90 && p[2] < 110; }

using RendererTest = test_fixtures::BackEndTest;
using test_fixtures::Count;

Eigen::Vector2i ToPixel(const Camera& camera, const Eigen::Vector3d& point, const Image& image) {
  return test_fixtures::ToPixelF(camera, point, image).cast<int>();
}

TEST_P(RendererTest, ContextReportsItsBackEndAndMakesItselfCurrent) {
  GlContextOptions options;
  options.backend = GetParam();
  auto context = GlContext::TryCreate(options);
  ASSERT_TRUE(context.ok()) << context.error().reason;
  EXPECT_EQ(context->backend(), GetParam());
  EXPECT_FALSE(context->description().empty());
  EXPECT_TRUE(context->MakeCurrent().ok());
  GlContext moved = std::move(context.value());
  EXPECT_TRUE(moved.valid());
}

TEST_P(RendererTest, DrawFillsTheImageAndReusesItsBuffer) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  EXPECT_EQ(renderer.width(), kCheckWidth);
  Scene scene = test_fixtures::EnglishStatusScene(StatusScreen::kPressStart);
  Image image;
  ASSERT_TRUE(renderer.Draw(scene, &image).ok());
  ASSERT_EQ(image.width, kCheckWidth);
  ASSERT_EQ(image.height, kCheckHeight);
  const uint8_t* buffer = image.rgba.data();
  ASSERT_TRUE(renderer.Draw(scene, &image).ok());
  EXPECT_EQ(image.rgba.data(), buffer);  // no reallocation on the second frame
  // The top-left corner is the calm background, opaque.
  const uint8_t* corner = image.Pixel(0, 0);
  EXPECT_NEAR(corner[0], kCalmBackground.r * 255, 3);
  EXPECT_NEAR(corner[2], kCalmBackground.b * 255, 3);
  EXPECT_EQ(corner[3], 255);
}

TEST_P(RendererTest, PosesMatchTheirReferenceImages) {
  Renderer renderer = MakeRenderer(kReferenceWidth, kReferenceHeight);
  const double aspect = Aspect(kReferenceWidth, kReferenceHeight);
  const ExerciseTick apex = MakeTick(test_fixtures::kApexFrame, 20, true);
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer,
                BuildExerciseScene(FrameOf(apex, true, FigureLayout::kSideBySide), aspect)),
      "pose_apex_side_by_side"));
  const ExerciseTick rest = MakeTick(test_fixtures::kRestFrame, test_fixtures::kRestFrame, false);
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer,
                BuildExerciseScene(FrameOf(rest, false, FigureLayout::kSuperimposed), aspect)),
      "pose_rest_superimposed"));
  const ExerciseTick super = MakeTick(test_fixtures::kApexFrame, 25, true);
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer,
                BuildExerciseScene(FrameOf(super, true, FigureLayout::kSuperimposed), aspect)),
      "pose_apex_superimposed"));
}

TEST_P(RendererTest, StatusScreensMatchTheirReferenceImages) {
  Renderer renderer = MakeRenderer(kReferenceWidth, kReferenceHeight);
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer, test_fixtures::EnglishStatusScene(StatusScreen::kPressStart)),
      "status_press_start"));
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer, test_fixtures::EnglishStatusScene(StatusScreen::kStepIntoView)),
      "status_step_into_view"));
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer, test_fixtures::EnglishStatusScene(StatusScreen::kSensorDisconnected)),
      "status_sensor_disconnected"));
  EXPECT_TRUE(MatchesReference(
      DrawScene(&renderer, test_fixtures::EnglishStatusScene(StatusScreen::kWellDone, "Score 87")),
      "status_well_done"));
}

TEST_P(RendererTest, TherapistIsBlueAndPatientRedWhereTheyStand) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  const ExerciseTick tick = MakeTick(test_fixtures::kApexFrame, 20, true);
  const Scene scene = BuildExerciseScene(FrameOf(tick, true, FigureLayout::kSideBySide),
                                         Aspect(kCheckWidth, kCheckHeight));
  ASSERT_EQ(scene.figures.size(), 2u);
  const Image image = DrawScene(&renderer, scene);
  for (size_t f = 0; f < 2; ++f) {
    const FigureDrawable& figure = scene.figures[f];
    ASSERT_GE(figure.pelvis, 0);
    const Eigen::Vector2i pelvis = ToPixel(scene.camera, figure.joints[figure.pelvis], image);
    const int blue = Count(image, pelvis.x() - 3, pelvis.y() - 3, pelvis.x() + 4, pelvis.y() + 4,
                           IsTherapistBlue);
    const int red =
        Count(image, pelvis.x() - 3, pelvis.y() - 3, pelvis.x() + 4, pelvis.y() + 4, IsPatientRed);
    if (f == 0) {
      EXPECT_EQ(blue, 49) << "therapist's pelvis at " << pelvis.transpose();
      EXPECT_EQ(red, 0);
    } else {
      EXPECT_EQ(red, 49) << "patient's pelvis at " << pelvis.transpose();
      EXPECT_EQ(blue, 0);
    }
  }
  // Therapist on the left half, patient on the right (side by side).
  EXPECT_GT(Count(image, 0, 0, kCheckWidth / 2, kCheckHeight, IsTherapistBlue), 2000);
  EXPECT_LT(Count(image, kCheckWidth / 2 + 40, 0, kCheckWidth, kCheckHeight, IsTherapistBlue), 50);
  // The arrow is green, the highlight amber.
  EXPECT_GT(Count(image, 0, 0, kCheckWidth, kCheckHeight, IsCorrectionGreen), 100);
  ASSERT_EQ(scene.highlights.size(), 1u);
  const Eigen::Vector2i glow = ToPixel(scene.camera, scene.highlights[0].centre, image);
  EXPECT_GT(Count(image, glow.x() - 8, glow.y() - 8, glow.x() + 8, glow.y() + 8, IsAmber), 20);
}

TEST_P(RendererTest, RaisedArmShowsAboveTheShoulderLineAndRestingArmDoesNot) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  const motion::Skeleton& skeleton = test_fixtures::AbductionRecording().skeleton();
  for (const int frame : {test_fixtures::kApexFrame, test_fixtures::kRestFrame}) {
    const ExerciseTick tick = MakeTick(frame, frame, false);
    ExerciseFrame inputs = FrameOf(tick, false, FigureLayout::kSideBySide);
    inputs.patient_joint_names = {};  // the therapist alone
    inputs.patient_positions = {};
    inputs.patient_tracked = {};
    const Scene scene = BuildExerciseScene(inputs, Aspect(kCheckWidth, kCheckHeight));
    const Image image = DrawScene(&renderer, scene);
    const auto& p = tick.pose.positions;
    const Eigen::Vector2i head = ToPixel(scene.camera, p[skeleton.Find("Head")], image);
    const int shoulder_row =
        std::min(ToPixel(scene.camera, p[skeleton.Find("ShoulderLeft")], image).y(),
                 ToPixel(scene.camera, p[skeleton.Find("ShoulderRight")], image).y());
    // Above the shoulder line, away from the head and neck's columns: only a raised arm.
    const int head_half_width = kCheckHeight / 12;
    const int beside_head =
        Count(image, 0, 0, head.x() - head_half_width, shoulder_row - 10, IsTherapistBlue) +
        Count(image, head.x() + head_half_width, 0, kCheckWidth, shoulder_row - 10,
              IsTherapistBlue);
    if (frame == test_fixtures::kApexFrame) {
      EXPECT_GT(beside_head, 300) << "raised arm above the shoulders";
    } else {
      EXPECT_LT(beside_head, 20) << "arms down";
    }
  }
}

TEST_P(RendererTest, TextIsDrawnWhereTheSceneAsksAndNowhereElse) {
  Renderer renderer = MakeRenderer(kCheckWidth, kCheckHeight);
  const ExerciseTick tick = MakeTick(test_fixtures::kApexFrame, 20, true);
  Scene scene = BuildExerciseScene(FrameOf(tick, true, FigureLayout::kSideBySide),
                                   Aspect(kCheckWidth, kCheckHeight));
  const int band = static_cast<int>(kInstructionHeight * kCheckHeight) + 10;
  const Image with_text = DrawScene(&renderer, scene);
  EXPECT_GT(Count(with_text, kCheckWidth / 4, 0, 3 * kCheckWidth / 4, band, IsInk), 400);
  scene.texts.clear();
  const Image without = DrawScene(&renderer, scene);
  EXPECT_EQ(Count(without, kCheckWidth / 4, 0, 3 * kCheckWidth / 4, band, IsInk), 0);

  const Image status =
      DrawScene(&renderer, test_fixtures::EnglishStatusScene(StatusScreen::kSensorDisconnected));
  const int title_top = static_cast<int>(kStatusTitleY * kCheckHeight);
  const int title_bottom = title_top + static_cast<int>(kStatusTitleHeight * kCheckHeight);
  EXPECT_GT(Count(status, 0, title_top, kCheckWidth, title_bottom,
                  [](const uint8_t* px) { return px[0] > px[2] + 60 && px[1] < 100; }),
            1000)
      << "the disconnected title is dark red";
}

TEST_P(RendererTest, RejectsASizeOutsideItsRange) {
  RendererOptions options;
  options.width = 8;
  options.context.backend = GetParam();
  auto renderer = Renderer::TryCreate(options);
  ASSERT_FALSE(renderer.ok());
  EXPECT_NE(renderer.error().reason.find("8x720"), std::string::npos) << renderer.error().reason;
  EXPECT_THROW(Renderer::Create(options), std::runtime_error);
}

TEST_P(RendererTest, MissingFontLeavesTheTextOutAndNamesTheFile) {
  RendererOptions options;
  options.width = 64;
  options.height = 64;
  options.font_path = "/nonexistent/font.ttf";
  options.context.backend = GetParam();
  auto renderer = Renderer::TryCreate(options);
  ASSERT_TRUE(renderer.ok()) << renderer.error().reason;
  Scene scene;
  scene.texts.push_back(TextDrawable{.text = "hello"});
  Image image;
  ASSERT_TRUE(renderer->Draw(scene, &image).ok()) << "the frame shows without its text";
  ASSERT_TRUE(renderer->font_failure().has_value());
  EXPECT_NE(renderer->font_failure()->Message().find("/nonexistent/font.ttf"), std::string::npos)
      << renderer->font_failure()->Message();
  const Image again = DrawScene(&*renderer, scene);
  EXPECT_EQ(again.width, 64);
}

INSTANTIATE_TEST_SUITE_P(BackEnds, RendererTest,
                         ::testing::Values(GlBackend::kEglSurfaceless, GlBackend::kEglDevice,
                                           GlBackend::kOsMesa),
                         test_fixtures::BackEndTestName);

}  // namespace
}  // namespace vt::render
