// The Wayland sink: a compositor that is not there is told apart from one that fails; under a
// real compositor (headless cage, tests/headless_cage.h) the window takes the output's size and
// shows, pixel for pixel, what the offscreen renderer draws; a frame of another aspect is
// letter-boxed; and a compositor that goes away mid-run stops the frames after one error,
// without waiting or spinning. Also the fitting arithmetic and the window back end's names.
#include "render/wayland_sink.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "headless_cage.h"
#include "render/exercise_scene.h"
#include "render/letterbox.h"
#include "render/png_io.h"
#include "render/status_scene.h"
#include "render_fixtures.h"

namespace vt::render {
namespace {

using test_fixtures::Compare;
using test_fixtures::ImageDelta;

// What a screenshot of the window may differ from the offscreen frame by: the mean over pixels of
// the largest channel difference, 0..255, and the largest. The offscreen frame is drawn upside
// down for its read-back, the window's straight into the window the right way up (no copy), so
// llvmpipe sets up each triangle from mirrored vertices and rounds some interpolated colours
// differently: measured mean 0.45 and 0.33, max 2 (a blit of the same frame measured 0).
constexpr double kMaxMeanDelta = 1.0;
constexpr int kMaxDelta = 4;

// Sets an environment variable (or unsets it, for nullopt) for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      setenv(name, value->c_str(), 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(Letterbox, FitsTheFrameCentredWithItsAspect) {
  EXPECT_EQ(FitCentred(1280, 720, 1280, 720), (PixelRect{0, 0, 1280, 720}));
  EXPECT_EQ(FitCentred(1280, 720, 1920, 1080), (PixelRect{0, 0, 1920, 1080}));
  // 16:9 on 16:10: bars above and below.
  EXPECT_EQ(FitCentred(1280, 720, 1920, 1200), (PixelRect{0, 60, 1920, 1080}));
  // 4:3 on 16:9: bars left and right.
  EXPECT_EQ(FitCentred(640, 480, 1280, 720), (PixelRect{160, 0, 960, 720}));
  // Smaller windows scale down.
  EXPECT_EQ(FitCentred(1280, 720, 640, 480), (PixelRect{0, 60, 640, 360}));
}

TEST(WaylandSink, WithoutACompositorSaysSoAndIsToldApartFromAFailure) {
  const ScopedEnv no_handed_socket("WAYLAND_SOCKET", std::nullopt);
  {
    const ScopedEnv unset("WAYLAND_DISPLAY", std::nullopt);
    bool no_compositor = false;
    auto sink = WaylandSink::TryOpen({}, &no_compositor);
    ASSERT_FALSE(sink.ok());
    EXPECT_TRUE(no_compositor);
    EXPECT_NE(sink.error().Message().find("WAYLAND_DISPLAY is not set"), std::string::npos)
        << sink.error().Message();
  }
  {
    const ScopedEnv missing("WAYLAND_DISPLAY", "/nonexistent/wayland-7");
    bool no_compositor = false;
    auto sink = WaylandSink::TryOpen({}, &no_compositor);
    ASSERT_FALSE(sink.ok());
    EXPECT_TRUE(no_compositor);
    EXPECT_EQ(sink.error().Message(),
              "/nonexistent/wayland-7: no compositor: the socket is missing (No such file or "
              "directory)");
  }
  {
    // A socket name with no runtime folder to find it in.
    const ScopedEnv name("WAYLAND_DISPLAY", "wayland-7");
    const ScopedEnv no_runtime("XDG_RUNTIME_DIR", std::nullopt);
    bool no_compositor = false;
    auto sink = WaylandSink::TryOpen({}, &no_compositor);
    ASSERT_FALSE(sink.ok());
    EXPECT_TRUE(no_compositor);
    EXPECT_NE(sink.error().Message().find("XDG_RUNTIME_DIR is not set"), std::string::npos);
  }
}

TEST(GlBackends, AWindowContextNeedsAWindowAndEglWayland) {
  GlContextOptions options;
  options.backend = GlBackend::kEglWayland;
  auto no_window = GlContext::TryCreate(options);
  ASSERT_FALSE(no_window.ok());
  EXPECT_NE(no_window.error().reason.find("only the wayland sink makes one"), std::string::npos)
      << no_window.error().reason;
  EXPECT_EQ(*ParseGlBackend("egl-wayland"), GlBackend::kEglWayland);
  options.backend = GlBackend::kOsMesa;
  int not_a_window = 0;
  options.window.wayland_window = &not_a_window;
  auto wrong_backend = GlContext::TryCreate(options);
  ASSERT_FALSE(wrong_backend.ok());
  EXPECT_NE(wrong_backend.error().reason.find("through egl-wayland only, not osmesa"),
            std::string::npos)
      << wrong_backend.error().reason;
  // An offscreen context has no window to show.
  GlContextOptions offscreen_options;
  offscreen_options.backend = GlBackend::kEglSurfaceless;
  auto offscreen = GlContext::TryCreate(offscreen_options);
  ASSERT_TRUE(offscreen.ok()) << offscreen.error().reason;
  EXPECT_FALSE(offscreen->SwapBuffers().ok());
}

// Under headless cage: the sink's window, and a renderer drawing into it.
class WaylandSinkUnderCage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        test::TempDir("wayland_sink_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    ASSERT_TRUE(cage_.Start(dir_));
    cage_.ExportDisplay();
  }

  // A sink whose window starts at `width` x `height` until the compositor sizes it.
  std::unique_ptr<WaylandSink> OpenSink(int width = kKioskWidth, int height = kKioskHeight) {
    bool no_compositor = true;
    auto sink = WaylandSink::TryOpen({width, height}, &no_compositor);
    EXPECT_TRUE(sink.ok()) << sink.error().Message() << "\ncage:\n" << cage_.Log();
    EXPECT_FALSE(no_compositor);
    return sink.ok() ? std::move(*sink) : nullptr;
  }

  static std::optional<Renderer> MakeRenderer(int width, int height, NativeWindow window = {},
                                              GlBackend backend = GlBackend::kAuto) {
    RendererOptions options;
    options.width = width;
    options.height = height;
    options.samples = 0;
    options.context.backend = backend;
    options.context.window = window;
    auto renderer = Renderer::TryCreate(options);
    EXPECT_TRUE(renderer.ok()) << renderer.error().Message();
    if (!renderer.ok()) return std::nullopt;
    return std::move(*renderer);
  }

  // What the output shows now.
  std::optional<Image> Screenshot(const std::string& name) {
    const auto png = dir_ / (name + ".png");
    if (!cage_.Screenshot(png)) return std::nullopt;
    auto image = ReadPng(png.string());
    EXPECT_TRUE(image.ok()) << image.error().Message();
    if (!image.ok()) return std::nullopt;
    return std::move(*image);
  }

  static Scene ExerciseScene(double aspect) {
    static const test_fixtures::ExerciseTick apex =
        test_fixtures::MakeTick(test_fixtures::kApexFrame, 20, true);
    return BuildExerciseScene(test_fixtures::FrameOf(apex, true, FigureLayout::kSideBySide),
                              aspect);
  }

  std::filesystem::path dir_;
  test::HeadlessCage cage_;
};

TEST_F(WaylandSinkUnderCage, ShowsPixelForPixelWhatTheOffscreenRendererDraws) {
  // The window starts at another size: the compositor's configure (the output's) must win.
  auto sink = OpenSink(640, 360);
  ASSERT_NE(sink, nullptr);
  EXPECT_EQ(sink->name(), "wayland");
  auto offscreen = MakeRenderer(kKioskWidth, kKioskHeight, {}, GlBackend::kEglSurfaceless);
  ASSERT_TRUE(offscreen.has_value());
  auto windowed = MakeRenderer(kKioskWidth, kKioskHeight, sink->window());
  ASSERT_TRUE(windowed.has_value());
  EXPECT_EQ(windowed->context().backend(), GlBackend::kEglWayland);

  for (const auto& [name, scene] :
       {std::pair{std::string("exercise"), ExerciseScene(16.0 / 9.0)},
        std::pair{std::string("score"),
                  test_fixtures::EnglishStatusScene(StatusScreen::kWellDone, "Score 87")}}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(offscreen->context().MakeCurrent().ok());
    Image expected;
    ASSERT_TRUE(offscreen->Draw(scene, &expected).ok());
    ASSERT_TRUE(windowed->context().MakeCurrent().ok());
    Image unused;
    // Two frames: the first may still be at the window's first size (cage sizes a window once
    // it is mapped), the second waits for the first to be shown and takes the output's size.
    for (int64_t index = 0; index < 2; ++index) {
      const Status shown = sink->Present(*windowed, scene, &unused, index);
      ASSERT_TRUE(shown.ok()) << shown.error().Message();
    }
    EXPECT_EQ(sink->width(), test::HeadlessCage::kWidth);
    EXPECT_EQ(sink->height(), test::HeadlessCage::kHeight);
    // The same rasteriser on both sides, drawn the other way up (kMaxMeanDelta). Present returns
    // once the frame is committed: a few tries, 100 ms apart, for it to be on the output.
    std::optional<Image> actual;
    ImageDelta delta{255.0, 255.0};
    for (int attempt = 0; attempt < 10 && delta.mean > kMaxMeanDelta; ++attempt) {
      if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      actual = Screenshot(name);
      ASSERT_TRUE(actual.has_value());
      ASSERT_EQ(actual->width, expected.width);
      ASSERT_EQ(actual->height, expected.height);
      delta = Compare(*actual, expected);
    }
    EXPECT_LE(delta.mean, kMaxMeanDelta) << "max " << delta.max;
    EXPECT_LE(delta.max, kMaxDelta);
  }
  EXPECT_GE(sink->frames_paced(), 3);
  EXPECT_FALSE(sink->stopped());
  // A frame from an image is refused, saying how frames reach this sink.
  EXPECT_FALSE(sink->Show(Image{}, 9).ok());
}

TEST_F(WaylandSinkUnderCage, FitsAFrameOfAnotherAspectBetweenBlackBars) {
  auto sink = OpenSink();
  ASSERT_NE(sink, nullptr);
  auto windowed = MakeRenderer(640, 480, sink->window());
  ASSERT_TRUE(windowed.has_value());
  const Scene scene = test_fixtures::EnglishStatusScene(StatusScreen::kWellDone, "Score 87");
  Image unused;
  for (int64_t index = 0; index < 2; ++index) {
    ASSERT_TRUE(sink->Present(*windowed, scene, &unused, index).ok());
  }
  // 4:3 in 1280x720: 960x720 in the middle, 160-pixel black bars left and right.
  auto is_black = [](const uint8_t* p) { return p[0] == 0 && p[1] == 0 && p[2] == 0; };
  auto is_background = [&](const uint8_t* p) { return !is_black(p); };
  std::optional<Image> shot;
  for (int attempt = 0; attempt < 10; ++attempt) {  // until the last frame is on the output
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    shot = Screenshot("pillarbox");
    ASSERT_TRUE(shot.has_value());
    if (test_fixtures::Count(*shot, 160, 0, 1120, 720, is_background) > 900 * 700) break;
  }
  EXPECT_EQ(test_fixtures::Count(*shot, 0, 0, 160, 720, is_black), 160 * 720);
  EXPECT_EQ(test_fixtures::Count(*shot, 1120, 0, 1280, 720, is_black), 160 * 720);
  EXPECT_GT(test_fixtures::Count(*shot, 160, 0, 1120, 720, is_background), 900 * 700);
}

TEST_F(WaylandSinkUnderCage, ACompositorThatGoesAwayStopsTheFramesAfterOneError) {
  auto sink = OpenSink();
  ASSERT_NE(sink, nullptr);
  auto windowed = MakeRenderer(320, 180, sink->window());
  ASSERT_TRUE(windowed.has_value());
  const Scene scene = test_fixtures::EnglishStatusScene(StatusScreen::kPressStart);
  Image unused;
  ASSERT_TRUE(sink->Present(*windowed, scene, &unused, 0).ok());
  cage_.Stop();

  const Status lost = sink->Present(*windowed, scene, &unused, 1);
  ASSERT_FALSE(lost.ok());
  EXPECT_NE(lost.error().Message().find("the connection to the compositor failed"),
            std::string::npos)
      << lost.error().Message();
  EXPECT_NE(lost.error().Message().find("no more frames are drawn"), std::string::npos);
  EXPECT_TRUE(sink->stopped());
  // Every later frame is dropped at once: no error to log again, no wait, no GL.
  const auto start = std::chrono::steady_clock::now();
  for (int64_t index = 2; index < 1000; ++index) {
    ASSERT_TRUE(sink->Present(*windowed, scene, &unused, index).ok());
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(50));
  // The renderer, then the sink, close on a dead connection without a crash.
  windowed.reset();
  sink.reset();
}

}  // namespace
}  // namespace vt::render
