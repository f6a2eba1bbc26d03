// The kiosk under a real Wayland compositor (issue #21: "the headless cage test"): the service on
// the virtual clock with [render] sink = "wayland" under headless cage (tests/headless_cage.h),
// screenshots taken with grim of the idle, exercise and score screens, each compared with what
// the PNG sink draws for the same tick of the same session. Also the kiosk session's shape
// (vtherapistd as cage's application, as cage's user, on the real clock), a compositor that is
// not there (one log line, the session goes on) and one that goes away mid-run.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "daemon/core/service.h"
#include "daemon_process.h"
#include "headless_cage.h"
#include "render/image.h"
#include "render/png_io.h"
#include "service_fixture.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

// The session of these tests, drawn every half second (15 ticks at 30 Hz) at the kiosk's
// 1280x720: idle until START at 2 s, a 1 s countdown, one exercise of two repetitions, then the
// score screen until the end (40 s).
constexpr int kEveryNTicks = 15;
constexpr int64_t kTicks = 30 * 40;

std::string KioskConfig(const fs::path& dir, const std::string& sink_keys) {
  return "[session]\ncountdown_s = 1\ndone_s = 60\n"
         "[buttons]\nkind = \"scripted\"\nscript = \"" +
         (dir / "buttons.txt").string() + "\"\n[render]\n" + sink_keys +
         "every_n_ticks = " + std::to_string(kEveryNTicks) + "\n" + test_fixture::ShippedBodies() +
         test_fixture::ShippedProgram("hold_s = 1\nwait_s = 1\nrepetitions = 2\n");
}

// The mean over pixels of the largest RGB channel difference, 0..255 (infinite for images of
// different sizes): render/render_fixtures.h's measure.
double MeanDelta(const render::Image& a, const render::Image& b) {
  if (a.width != b.width || a.height != b.height) return 1e9;
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.Pixel(x, y);
      const uint8_t* q = b.Pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int{p[c]} - int{q[c]}));
      sum += worst;
    }
  }
  return sum / (static_cast<double>(a.width) * a.height);
}

// The same renderer (llvmpipe) draws both sides and the compositor copies the window's pixels
// one for one; the PNG sink's frame is drawn upside down for its read-back and the window's the
// right way up, straight into it, which rounds some interpolated colours by a level or two
// (tests/render/wayland_sink_test.cc: mean 0.3-0.5, max 2). The screens differ from each other
// by far more (the checks below).
constexpr double kMaxMeanDelta = 1.0;
// Two different screens of this session differ by at least this much (measured: idle against
// score 8.3, idle against exercise 31, exercise against score 31).
constexpr double kMinMeanDeltaOfOtherScreens = 3.0;

render::Image ReadImage(const fs::path& path) {
  auto image = render::ReadPng(path.string());
  EXPECT_TRUE(image.ok()) << image.error().Message();
  return image.ok() ? std::move(*image) : render::Image{};
}

TEST(WaylandKiosk, ShowsTheIdleExerciseAndScoreScreensAsThePngSinkDrawsThem) {
  const fs::path dir = test::TempDir("wayland_kiosk_screens");
  test::WriteText(dir / "buttons.txt", "2.0 start tap\n");
  // The reference: the same session, its frames written by the PNG sink.
  fs::create_directories(dir / "png");
  {
    Service service(
        test_fixture::VirtualService(
            dir / "png", KioskConfig(dir, "sink = \"png\"\npng_dir = \"frames\"\n"), kTicks),
        nullptr);
    ASSERT_EQ(service.Run(), 0);
    ASSERT_EQ(service.render_failures(), 0);
  }

  test::HeadlessCage cage;
  ASSERT_TRUE(cage.Start(dir));
  cage.ExportDisplay();
  fs::create_directories(dir / "wayland");
  Service service(test_fixture::VirtualService(dir / "wayland",
                                               KioskConfig(dir, "sink = \"wayland\"\n"), kTicks),
                  nullptr);
  ASSERT_NE(service.display(), nullptr) << cage.Log();
  EXPECT_EQ(service.display()->Describe().rfind(
                "wayland " + cage.socket() + " 1280x720, egl-wayland: ", 0),
            0u)
      << service.display()->Describe();

  // Frame n is drawn at tick 15 n, n / 2 s into the session.
  struct Moment {
    const char* screen;
    int frame;
    SessionState state;
  };
  const Moment moments[] = {{"idle", 2, SessionState::kIdle},
                            {"exercise", 14, SessionState::kExercise},
                            {"score", 79, SessionState::kDone}};
  std::vector<render::Image> references;
  for (const Moment& moment : moments) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", moment.frame);
    references.push_back(ReadImage(dir / "png/frames" / name));
  }
  for (size_t m = 0; m < std::size(moments); ++m) {
    const Moment& moment = moments[m];
    SCOPED_TRACE(moment.screen);
    // Run to just after the tick that draws the frame; the window holds it until the next
    // rendered tick.
    while (service.ticks() <= int64_t{moment.frame} * kEveryNTicks) ASSERT_TRUE(service.Step());
    ASSERT_EQ(service.session().state(), moment.state);
    const fs::path shot_path = dir / (std::string(moment.screen) + "_screenshot.png");
    render::Image shot;
    // Present returns once the frame is committed, before the compositor has shown it: a few
    // tries, 100 ms apart, for it to be on the output. A wrong screen never matches.
    for (int attempt = 0; attempt < 10; ++attempt) {
      if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ASSERT_TRUE(cage.Screenshot(shot_path));
      shot = ReadImage(shot_path);
      if (MeanDelta(shot, references[m]) <= kMaxMeanDelta) break;
    }
    ASSERT_EQ(shot.width, test::HeadlessCage::kWidth);
    ASSERT_EQ(shot.height, test::HeadlessCage::kHeight);
    EXPECT_LE(MeanDelta(shot, references[m]), kMaxMeanDelta)
        << "screenshot " << shot_path << " against the PNG sink's frame " << moment.frame;
    // And it is that screen: the session's other screens differ from it.
    for (size_t other = 0; other < std::size(moments); ++other) {
      if (other == m) continue;
      EXPECT_GE(MeanDelta(shot, references[other]), kMinMeanDeltaOfOtherScreens)
          << "the " << moment.screen << " screenshot looks like the " << moments[other].screen
          << " screen";
    }
  }
  while (service.Step()) {
  }
  EXPECT_EQ(service.render_failures(), 0);
  EXPECT_EQ(service.display()->frames_shown(), kTicks / kEveryNTicks);
}

TEST(WaylandKiosk, ACompositorThatGoesAwayIsOneFailedFrameAndTheSessionGoesOn) {
  const fs::path dir = test::TempDir("wayland_kiosk_gone");
  test::WriteText(dir / "buttons.txt", "2.0 start tap\n");
  test::HeadlessCage cage;
  ASSERT_TRUE(cage.Start(dir));
  cage.ExportDisplay();
  Service service(test_fixture::VirtualService(dir,
                                               KioskConfig(dir,
                                                           "sink = \"wayland\"\nwidth = 320\n"
                                                           "height = 180\n"),
                                               kTicks),
                  nullptr);
  ASSERT_NE(service.display(), nullptr) << cage.Log();
  for (int i = 0; i < 90; ++i) ASSERT_TRUE(service.Step());
  EXPECT_EQ(service.render_failures(), 0);
  cage.Stop();
  while (service.Step()) {
  }
  // The one frame that found the connection broken; the rest were dropped without a word.
  EXPECT_EQ(service.render_failures(), 1);
  EXPECT_EQ(service.session().state(), SessionState::kDone);
}

TEST(WaylandKiosk, WithoutACompositorTheDaemonSaysSoOnceAndRunsTheSession) {
  const fs::path dir = test::TempDir("wayland_kiosk_none");
  test::WriteText(dir / "buttons.txt", "2.0 start tap\n");
  test::WriteText(dir / "service.toml", KioskConfig(dir, "sink = \"wayland\"\n"));
  const test::DaemonRun run =
      test::RunDaemon(dir,
                      {"--config", (dir / "service.toml").string(), "--clock", "virtual",
                       "--max-ticks", std::to_string(kTicks), "--db", (dir / "s.db").string()},
                      {"WAYLAND_DISPLAY=" + (dir / "wayland-9").string()});
  EXPECT_EQ(run.status, 0) << run.err;
  const std::string line = "vtherapistd: no display, the session goes on without a screen: " +
                           (dir / "wayland-9").string() +
                           ": no compositor: the socket is missing (No such file or directory)\n";
  EXPECT_NE(run.err.find(line), std::string::npos) << run.err;
  size_t mentions = 0;
  for (size_t at = run.err.find("display"); at != std::string::npos;
       at = run.err.find("display", at + 1)) {
    ++mentions;
  }
  EXPECT_EQ(mentions, 1u) << run.err;
  EXPECT_NE(run.out.find("\"status\": \"completed\""), std::string::npos) << run.out;
}

// The kiosk session's shape (systemd/vtherapist-kiosk.service): cage starts vtherapistd as its
// application, as cage's user, with only the environment cage gives it, on the real clock; the
// daemon draws on its own thread at the compositor's pace. Stopped as the unit stops it (its
// ExecStop=: SIGTERM to the daemon alone), the daemon ends the session and cage ends by itself.
TEST(WaylandKiosk, RunsTheDaemonAsCagesApplicationAndStopsAsTheUnitDoes) {
  const fs::path dir = test::TempDir("wayland_kiosk_session");
  // Everything the daemon reads or writes lies in a folder of cage's user: the tree the tests
  // run from need not be readable by it.
  const fs::path kiosk = dir / "kiosk";
  fs::create_directories(kiosk / "exercises");
  fs::copy(test::DaemonBinary(), kiosk / "vtherapistd");
  fs::copy(vt::test::ConfigDir() + "/exercises/shoulder-abduction-right",
           kiosk / "exercises/shoulder-abduction-right", fs::copy_options::recursive);
  test::WriteText(kiosk / "service.toml",
                  "[session]\nauto_start = true\ncountdown_s = 1\n"
                  "[render]\nsink = \"wayland\"\nfigure = \"capsules\"\n"
                  "[program]\nname = \"kiosk\"\nlibrary = \"exercises\"\n"
                  "[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\n");
  test::HeadlessCage cage;
  fs::create_directories(dir / "cage");
  ASSERT_TRUE(test::HeadlessCage::GiveToCageUser(kiosk));
  ASSERT_TRUE(cage.Start(dir / "cage", (kiosk / "vtherapistd").string() + " --config " +
                                           (kiosk / "service.toml").string() + " --db " +
                                           (kiosk / "s.db").string()));
  ASSERT_TRUE(test::WaitFor(
      [&] { return cage.Log().find("vtherapistd: display: ") != std::string::npos; }, 30))
      << cage.Log();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // 60 ticks drawn
  ASSERT_TRUE(cage.SignalApplication(SIGTERM));
  ASSERT_EQ(cage.WaitForExit(30), 0) << cage.Log();
  const std::string log = cage.Log();
  EXPECT_NE(log.find("vtherapistd: display: wayland "), std::string::npos) << log;
  EXPECT_NE(log.find(", own thread"), std::string::npos) << log;
  EXPECT_NE(log.find("vtherapistd: signal 15: stopping"), std::string::npos) << log;
  EXPECT_NE(log.find("\"status\": \"stopped\""), std::string::npos) << log;
  EXPECT_EQ(log.find("frame not shown"), std::string::npos) << log;
  EXPECT_EQ(log.find("no display"), std::string::npos) << log;
  EXPECT_EQ(log.find("Assertion"), std::string::npos) << log;
  // cage exits 0 whatever its application did: the sanitizer build's reports are read here.
  EXPECT_EQ(log.find("Sanitizer"), std::string::npos) << log;
  EXPECT_EQ(log.find("runtime error:"), std::string::npos) << log;
}

}  // namespace
}  // namespace vt::daemon
