// Fixtures shared by the render tests: scenes of a real recording, and image comparison with
// max/mean thresholds that tolerate software rasterisers (STYLE.md, Magnum's render tests).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "motion/forward_kinematics.h"
#include "motion/motion_file.h"
#include "render/exercise_scene.h"
#include "render/image.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/status_scene.h"
#include "test_support.h"

namespace vt::render::test_fixtures {

// A status screen with the kiosk's English words (the daemon takes them from its message
// catalogue, config/message_id.cc; the reference pictures were drawn with these).
inline Scene EnglishStatusScene(StatusScreen screen, std::string_view score = {}) {
  switch (screen) {
    case StatusScreen::kPressStart:
      return BuildStatusScene(screen,
                              {"Press START", "Press the START button to begin your exercise", {}});
    case StatusScreen::kStepIntoView:
      return BuildStatusScene(screen,
                              {"Step into view", "Stand about 2 m in front of the screen", {}});
    case StatusScreen::kSensorDisconnected:
      return BuildStatusScene(
          screen, {"Sensor disconnected", "Check the sensor cable. We will resume.", {}});
    case StatusScreen::kWellDone:
      return BuildStatusScene(screen, {"Well done!", "Your session is complete", score});
  }
  return {};
}

// UI-PRMD movement 7 (shoulder abduction): its fitted skeleton plays the therapist, its tracked
// joints the patient.
struct Recording {
  motion::MotionFile file;
  const motion::Skeleton& skeleton() const { return file.document.skeleton; }
  const motion::SkeletonStream& stream() const { return *file.stream; }
};

inline const Recording& AbductionRecording() {
  static const Recording* recording = [] {
    auto file = motion::ReadMotionFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
    if (!file.ok() || !file->stream.has_value()) {
      ADD_FAILURE() << "cannot read the recording";
      std::abort();
    }
    return new Recording{std::move(file.value())};
  }();
  return *recording;
}

// The apex frame of the abduction (one wrist above the shoulders).
inline constexpr int kApexFrame = 34;
inline constexpr int kRestFrame = 0;

// Holds what an ExerciseFrame points into.
struct ExerciseTick {
  motion::ModelPose pose;
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> positions;
  std::vector<uint8_t> tracked;
  std::vector<std::string> violated;
  // The raised arm's side ("Left" or "Right") at the apex.
  std::string side;
};

// The therapist at `therapist_frame`, the patient's tracked joints at `patient_frame`; with
// `feedback`, an upward arrow at the patient's raised wrist and its elbow highlighted.
inline ExerciseTick MakeTick(int therapist_frame, int patient_frame, bool feedback) {
  const Recording& recording = AbductionRecording();
  ExerciseTick tick;
  motion::LocalPose local;
  recording.file.document.clip.FramePose(therapist_frame, &local);
  motion::LocalToModel(recording.skeleton(), local, &tick.pose);
  const motion::SkeletonStream& stream = recording.stream();
  tick.names = stream.joint_names;
  for (int j = 0; j < stream.joint_count(); ++j) {
    tick.positions.push_back(stream.position(patient_frame, j));
    tick.tracked.push_back(stream.is_tracked(patient_frame, j) ? 1 : 0);
  }
  const auto& skeleton = recording.skeleton();
  const motion::ModelPose& apex = [&] {
    static motion::ModelPose pose;
    motion::LocalPose apex_local;
    recording.file.document.clip.FramePose(kApexFrame, &apex_local);
    motion::LocalToModel(skeleton, apex_local, &pose);
    return pose;
  }();
  tick.side = apex.positions[skeleton.Find("WristLeft")].y() >
                      apex.positions[skeleton.Find("WristRight")].y()
                  ? "Left"
                  : "Right";
  if (feedback) tick.violated.push_back("Elbow" + tick.side);
  return tick;
}

inline ExerciseFrame FrameOf(const ExerciseTick& tick, bool feedback, FigureLayout layout) {
  ExerciseFrame frame;
  frame.therapist_skeleton = &AbductionRecording().skeleton();
  frame.therapist_pose = &tick.pose;
  frame.patient_joint_names = tick.names;
  frame.patient_positions = tick.positions;
  frame.patient_tracked = tick.tracked;
  frame.violated_joints = tick.violated;
  frame.layout = layout;
  if (feedback) {
    frame.arrow = CorrectionArrow{"Wrist" + tick.side, Eigen::Vector3d::UnitY(), 0.25};
    frame.instruction = "Raise your arm higher";
    frame.repetition = "Repetition 3 of 10";
    frame.score = "Score 72";
    frame.score_detail = "Wrist 25 cm below the target";
  }
  return frame;
}

// A test run once per GL back end: a renderer of the back end under test, and drawing with it.
class BackEndTest : public ::testing::TestWithParam<GlBackend> {
 protected:
  // References are single-sampled: the cheapest, most stable output.
  Renderer MakeRenderer(int width, int height) {
    RendererOptions options;
    options.width = width;
    options.height = height;
    options.samples = 0;
    options.context.backend = GetParam();
    auto renderer = Renderer::TryCreate(options);
    if (!renderer.ok()) {
      ADD_FAILURE() << renderer.error().reason;
      throw std::runtime_error(renderer.error().reason);
    }
    return std::move(renderer.value());
  }

  Image DrawScene(Renderer* renderer, const Scene& scene) {
    Image image;
    auto drawn = renderer->Draw(scene, &image);
    EXPECT_TRUE(drawn.ok()) << drawn.error().reason;
    return image;
  }

  static double Aspect(int w, int h) { return static_cast<double>(w) / h; }
};

// "eglsurfaceless", "egldevice", "osmesa": the parameterised tests' names.
inline std::string BackEndTestName(const ::testing::TestParamInfo<GlBackend>& param_info) {
  std::string name(GlBackendName(param_info.param));
  std::erase(name, '-');
  return name;
}

// Counts pixels in the rectangle [x0, x1) x [y0, y1) (clamped to the image) passing `test`.
template <typename Test>
int Count(const Image& image, int x0, int y0, int x1, int y1, Test test) {
  int count = 0;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      if (test(image.Pixel(x, y))) ++count;
    }
  }
  return count;
}

// Where `point` lands in `image`, pixels (not rounded).
inline Eigen::Vector2d ToPixelF(const Camera& camera, const Eigen::Vector3d& point,
                                const Image& image) {
  const Eigen::Vector2d s = camera.ProjectToScreen(point);
  return {s.x() * image.width, s.y() * image.height};
}

// Per-pixel difference statistics of two same-size images, over the RGB channels.
struct ImageDelta {
  double max = 0.0;   // largest channel difference, 0..255
  double mean = 0.0;  // mean over pixels of the largest channel difference
};

inline ImageDelta Compare(const Image& a, const Image& b) {
  ImageDelta delta;
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.Pixel(x, y);
      const uint8_t* q = b.Pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int{p[c]} - int{q[c]}));
      delta.max = std::max(delta.max, static_cast<double>(worst));
      sum += worst;
    }
  }
  delta.mean = sum / (static_cast<double>(a.width) * a.height);
  return delta;
}

// Thresholds against the stored references: llvmpipe's rasterisation differs between Mesa
// versions and back ends along edges, so a few pixels may differ a lot (max) but the picture
// as a whole must not (mean).
inline constexpr double kMaxDeltaThreshold = 160.0;
inline constexpr double kMeanDeltaThreshold = 1.5;

// Compares `actual` with tests/data/render/`name`.png; with VT_UPDATE_RENDER_REFERENCES=1 in
// the environment, (re)writes the reference instead.
inline ::testing::AssertionResult MatchesReference(const Image& actual, const std::string& name) {
  const std::string path = test::TestData("render/" + name + ".png");
  if (const char* update = std::getenv("VT_UPDATE_RENDER_REFERENCES");
      update != nullptr && std::string(update) == "1") {
    auto written = WritePng(actual, path);
    if (!written.ok()) return ::testing::AssertionFailure() << written.error().Message();
    return ::testing::AssertionSuccess() << "reference written";
  }
  auto expected = ReadPng(path);
  if (!expected.ok()) return ::testing::AssertionFailure() << expected.error().Message();
  if (expected->width != actual.width || expected->height != actual.height) {
    return ::testing::AssertionFailure()
           << name << ": size " << actual.width << "x" << actual.height << " vs reference "
           << expected->width << "x" << expected->height;
  }
  const ImageDelta delta = Compare(actual, *expected);
  if (delta.max > kMaxDeltaThreshold || delta.mean > kMeanDeltaThreshold) {
    const auto failed =
        std::filesystem::temp_directory_path() / ("vt_render_failed_" + name + ".png");
    (void)WritePng(actual, failed.string());
    return ::testing::AssertionFailure()
           << name << ": max delta " << delta.max << " (limit " << kMaxDeltaThreshold
           << "), mean delta " << delta.mean << " (limit " << kMeanDeltaThreshold
           << "); actual image written to " << failed.string();
  }
  return ::testing::AssertionSuccess() << name << ": max " << delta.max << ", mean " << delta.mean;
}

}  // namespace vt::render::test_fixtures
