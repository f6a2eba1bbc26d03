// The KMS sink's parts that run without a card (this machine has no /dev/dri): the errors for a
// missing device and for paths that are not KMS devices; GBM on descriptors that are not DRM
// devices, through the real libgbm and Mesa's EGL; the GL context on a GBM surface picking the
// surface's XRGB8888 config; and the flip bookkeeping that decides which buffer the screen shows
// and which may be drawn into. The GBM page-flip path itself needs a card and is not run here.
#include "render/kms_sink.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "render/gl_context.h"
#include "render/kms_card.h"
#include "render/kms_flip_chain.h"
#include "render/kms_gbm_surface.h"
#include "render/renderer.h"
#include "render/status_scene.h"
#include "render_fixtures.h"

namespace vt::render {
namespace {

// DRM_FORMAT_XRGB8888 ("XR24"), spelled out so the test does not lean on the code's constant.
constexpr uint32_t kXr24 = 'X' | ('R' << 8) | ('2' << 16) | (uint32_t{'4'} << 24);

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A regular file in the test's temporary folder, removed with the object.
class TempFile {
 public:
  TempFile()
      : path_(std::filesystem::temp_directory_path() /
              ("kms_sink_test_" + std::to_string(getpid()))) {
    const int fd = open(path_.c_str(), O_CREAT | O_RDWR | O_TRUNC, 0600);
    if (fd >= 0) close(fd);
  }
  ~TempFile() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST(KmsCard, MissingDeviceIsNamed) {
  KmsOptions options;
  options.device = "/nonexistent/dri/card3";
  auto card = KmsCard::Open(options);
  ASSERT_FALSE(card.ok());
  EXPECT_EQ(card.error().file, "/nonexistent/dri/card3");
  EXPECT_TRUE(Contains(card.error().Message(), "cannot open the DRM device: No such file"))
      << card.error().Message();
}

TEST(KmsCard, CharacterDeviceThatIsNotDrmIsNotAKmsDevice) {
  KmsOptions options;
  options.device = "/dev/null";
  auto card = KmsCard::Open(options);
  ASSERT_FALSE(card.ok());
  EXPECT_EQ(card.error().file, "/dev/null");
  EXPECT_TRUE(Contains(card.error().reason, "not a KMS device")) << card.error().Message();
  EXPECT_TRUE(Contains(card.error().reason, "drmGetVersion failed")) << card.error().Message();
}

TEST(KmsCard, RegularFileIsNotAKmsDevice) {
  TempFile file;
  KmsOptions options;
  options.device = file.path();
  auto card = KmsCard::Open(options);
  ASSERT_FALSE(card.ok());
  EXPECT_EQ(card.error().file, file.path());
  EXPECT_TRUE(Contains(card.error().reason, "not a KMS device")) << card.error().Message();
}

TEST(KmsSink, NotAKmsDeviceFailsNamingThePathAndOpenThrows) {
  KmsOptions options;
  options.device = "/dev/null";
  auto sink = KmsSink::TryOpen(options);
  ASSERT_FALSE(sink.ok());
  EXPECT_TRUE(Contains(sink.error().Message(), "/dev/null: not a KMS device"))
      << sink.error().Message();
  try {
    KmsSink::Open(options);
    ADD_FAILURE() << "KmsSink::Open of /dev/null did not throw";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Contains(error.what(), "KMS display: /dev/null: not a KMS device")) << error.what();
  }
}

TEST(KmsSink, ScanWithoutCardsNamesTheFirstCard) {
  if (std::filesystem::exists("/dev/dri")) GTEST_SKIP() << "this machine has DRM devices";
  auto sink = KmsSink::TryOpen();
  ASSERT_FALSE(sink.ok());
  EXPECT_TRUE(Contains(sink.error().reason, "no usable DRM device (/dev/dri/card0: cannot open"))
      << sink.error().Message();
}

// libgbm refuses a regular file outright (EINVAL), and the error says which call failed.
TEST(KmsGbmSurface, RegularFileFailsInGbmCreateDevice) {
  TempFile file;
  const int fd = open(file.path().c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  auto surface = KmsGbmSurface::Create(fd, file.path(), 64, 64);
  close(fd);
  ASSERT_FALSE(surface.ok());
  EXPECT_EQ(surface.error().file, file.path());
  EXPECT_TRUE(Contains(surface.error().reason, "gbm_create_device failed"))
      << surface.error().Message();
}

// Mesa's libgbm takes any character device (its software kms_swrast back end asks the device
// nothing at first), and its EGL initialises on it; only allocating a buffer fails
// (DRM_IOCTL_MODE_CREATE_DUMB: ENOTTY). So the sink checks that a card is a KMS device before it
// makes a GBM device, and a GBM surface that never gets a buffer fails cleanly: the context is
// made on it with the XRGB8888 config (not Mesa's first, XR30), the swap fails naming EGL's
// error, and no front buffer can be locked.
TEST(KmsGbmSurface, NonDrmCharacterDeviceGivesAContextButNoBuffer) {
  const int fd = open("/dev/null", O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  auto surface = KmsGbmSurface::Create(fd, "/dev/null", 64, 64);
  if (!surface.ok()) {
    // Another libgbm may refuse it: then cleanly, naming the call.
    EXPECT_TRUE(Contains(surface.error().reason, "gbm_") ||
                Contains(surface.error().reason, "EGL on GBM"))
        << surface.error().Message();
    close(fd);
    GTEST_SKIP() << "this libgbm refuses /dev/null: " << surface.error().Message();
  }
  const NativeWindow window = (*surface)->window();
  EXPECT_TRUE(window.is_gbm());
  EXPECT_FALSE(window.empty());
  EXPECT_EQ(window.gbm_format, kXr24);
  {
    RendererOptions options;
    options.width = 64;
    options.height = 64;
    options.samples = 0;
    options.context.window = window;
    auto renderer = Renderer::TryCreate(options);
    ASSERT_TRUE(renderer.ok()) << renderer.error().Message();
    EXPECT_EQ(renderer->context().backend(), GlBackend::kEglGbm);
    EXPECT_EQ(renderer->context().window_format(), kXr24);
    auto drawn = renderer->DrawToWindow(
        test_fixtures::EnglishStatusScene(StatusScreen::kPressStart), 64, 64);
    ASSERT_FALSE(drawn.ok());
    EXPECT_TRUE(Contains(drawn.error().reason, "eglSwapBuffers failed")) << drawn.error().Message();
    auto locked = (*surface)->LockFront();
    ASSERT_FALSE(locked.ok());
    EXPECT_TRUE(Contains(locked.error().Message(), "/dev/null: gbm_surface_lock_front_buffer"))
        << locked.error().Message();
    EXPECT_EQ((*surface)->framebuffers_made(), 0);
  }  // the context goes before the surface it was made on
  surface->reset();
  close(fd);
}

TEST(GlContext, GbmWindowTakesOnlyEglGbm) {
  int stand_in = 0;  // never dereferenced: the back end is refused before the window is used
  GlContextOptions options;
  options.window.gbm_surface = &stand_in;
  options.window.gbm_device = &stand_in;
  options.backend = GlBackend::kOsMesa;
  auto refused = GlContext::TryCreate(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(Contains(refused.error().reason, "GBM surface is drawn into through egl-gbm only"))
      << refused.error().reason;
  GlContextOptions without_window;
  without_window.backend = GlBackend::kEglGbm;
  auto no_window = GlContext::TryCreate(without_window);
  ASSERT_FALSE(no_window.ok());
  EXPECT_TRUE(Contains(no_window.error().reason, "only the kms sink makes one"))
      << no_window.error().reason;
  auto parsed = ParseGlBackend("egl-gbm");
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(*parsed, GlBackend::kEglGbm);
  EXPECT_EQ(GlBackendName(GlBackend::kEglGbm), "egl-gbm");
}

struct Buffer {
  int id = 0;
};

TEST(FlipChain, FirstBufferIsShownByModeSetLaterOnesByFlips) {
  FlipChain<Buffer> chain;
  Buffer a{1}, b{2};
  EXPECT_TRUE(chain.needs_mode_set());
  EXPECT_FALSE(chain.Queued(&a)) << "a flip before anything is on the screen";
  Buffer* replaced = &b;
  ASSERT_TRUE(chain.Shown(&a, &replaced));
  EXPECT_EQ(replaced, nullptr);
  EXPECT_EQ(chain.front(), &a);
  EXPECT_FALSE(chain.needs_mode_set());
  ASSERT_TRUE(chain.Queued(&b));
  EXPECT_FALSE(chain.needs_mode_set());
  EXPECT_EQ(chain.pending(), &b);
}

TEST(FlipChain, AtMostOneFlipInFlight) {
  FlipChain<Buffer> chain;
  Buffer a{1}, b{2}, c{3};
  ASSERT_TRUE(chain.Shown(&a));
  ASSERT_TRUE(chain.Queued(&b));
  EXPECT_FALSE(chain.Queued(&c));
  EXPECT_FALSE(chain.Shown(&c)) << "a mode set would be hidden by the flip still in flight";
  EXPECT_EQ(chain.front(), &a);
  EXPECT_EQ(chain.pending(), &b);
  EXPECT_EQ(chain.Flipped(), &a);
  EXPECT_TRUE(chain.Queued(&c));
}

TEST(FlipChain, HandsABufferBackOnlyOnceTheScreenLeftIt) {
  FlipChain<Buffer> chain;
  Buffer a{1}, b{2};
  EXPECT_EQ(chain.Flipped(), nullptr) << "no flip in flight";
  ASSERT_TRUE(chain.Shown(&a));
  ASSERT_TRUE(chain.Queued(&b));
  // Until the flip's event, `a` is still scanned out and `b` waits for the vertical blank.
  EXPECT_EQ(chain.front(), &a);
  EXPECT_EQ(chain.Flipped(), &a);
  EXPECT_EQ(chain.front(), &b);
  EXPECT_FALSE(chain.flip_pending());
  EXPECT_EQ(chain.Flipped(), nullptr) << "the same flip reported twice";
}

// The sink's frame loop over a surface of four buffers (Mesa's GBM surfaces have four): each
// frame waits for the flip before it, hands back what the screen left, draws into a free buffer
// and flips to it. No buffer is ever drawn into while on the screen or waiting to be, none is
// handed back twice, and at most two are held (the front and the pending one).
TEST(FlipChain, FrameLoopNeverDrawsIntoAShownBuffer) {
  std::array<Buffer, 4> pool{};
  std::set<Buffer*> free_buffers;
  for (Buffer& buffer : pool) free_buffers.insert(&buffer);
  FlipChain<Buffer> chain;
  int mode_sets = 0;
  for (int frame = 0; frame < 50; ++frame) {
    if (chain.flip_pending()) {
      Buffer* left = chain.Flipped();
      ASSERT_NE(left, nullptr);
      ASSERT_TRUE(free_buffers.insert(left).second) << "handed back twice, frame " << frame;
    }
    ASSERT_FALSE(free_buffers.empty()) << "no buffer to draw into, frame " << frame;
    Buffer* drawn = *free_buffers.begin();
    ASSERT_NE(drawn, chain.front());
    ASSERT_NE(drawn, chain.pending());
    free_buffers.erase(drawn);
    if (chain.needs_mode_set()) {
      Buffer* replaced = nullptr;
      ASSERT_TRUE(chain.Shown(drawn, &replaced));
      EXPECT_EQ(replaced, nullptr);
      ++mode_sets;
    } else {
      ASSERT_TRUE(chain.Queued(drawn));
    }
    EXPECT_GE(free_buffers.size(), pool.size() - 2);
  }
  EXPECT_EQ(mode_sets, 1);
}

}  // namespace
}  // namespace vt::render
