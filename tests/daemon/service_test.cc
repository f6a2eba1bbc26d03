// The service in-process on the virtual clock, with fault injection between the loop and the
// body source: a sensor that vanishes mid-session and comes back.
#include "daemon/core/service.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "daemon/core/devices.h"
#include "daemon/store/session_store.h"
#include "daemon_process.h"
#include "hal/openni_depth_reader.h"
#include "render/png_io.h"
#include "service_fixture.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

// Passes another source through, except between `from_s` and `to_s` of the caller's clock,
// when the device is "unplugged".
class UnpluggedSource : public hal::BodySource {
 public:
  UnpluggedSource(std::unique_ptr<hal::BodySource> inner, double from_s, double to_s)
      : inner_(std::move(inner)), from_s_(from_s), to_s_(to_s) {}
  const std::vector<std::string>& joint_names() const override { return inner_->joint_names(); }
  hal::SourceStatus Poll(double now_s, hal::BodyFrame* frame) override {
    if (now_s >= from_s_ && now_s < to_s_) return hal::SourceStatus::kDisconnected;
    return inner_->Poll(now_s, frame);
  }
  std::string Describe() const override { return "unplugged " + inner_->Describe(); }

 private:
  std::unique_ptr<hal::BodySource> inner_;
  double from_s_, to_s_;
};

TEST(Service, ABodySourceThatFailsMidSessionPausesItAndNothingIsLost) {
  const auto dir = test::TempDir("service_unplugged");
  // The patient is a replayed real recording of the exercise, looping.
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nauto_start = true\n"
      "[body_source]\nkind = \"replay\"\nloop = true\nfile = \"" +
          vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv\"\n" +
          test_fixture::ShippedProgram("hold_s = 1\nwait_s = 1\nrepetitions = 6\n"),
      30 * 90);
  Service service(options, nullptr);
  // Unplugged from 12 s to 17 s of the session, in the middle of a repetition.
  service.ReplaceBodySource(std::make_unique<UnpluggedSource>(service.TakeBodySource(), 12, 17));
  ASSERT_EQ(service.Run(), 0);
  EXPECT_EQ(service.session().sessions_ended(), 1);

  auto store = SessionStore::Open(options.db_path);
  ASSERT_TRUE(store.ok());
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  ASSERT_EQ(sessions->size(), 1u);
  ASSERT_TRUE(sessions->front().end.has_value());
  EXPECT_EQ(sessions->front().end->status, SessionStatus::kCompleted);
  auto exercises = store->Exercises(sessions->front().id);
  ASSERT_TRUE(exercises.ok());
  auto reps = store->Repetitions(exercises->front().id);
  ASSERT_TRUE(reps.ok());
  ASSERT_EQ(reps->size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ((*reps)[i].record.index, i);
  auto events = store->Events(sessions->front().id);
  ASSERT_TRUE(events.ok());
  std::vector<std::string> faults, states;
  for (const auto& e : *events) {
    if (e.record.kind == "fault") faults.push_back(e.record.detail);
    if (e.record.kind == "state") states.push_back(e.record.detail);
  }
  EXPECT_EQ(faults, (std::vector<std::string>{"body source lost", "body source back"}));
  bool lost = false;
  for (const std::string& s : states) lost = lost || s.find("-> sensor-lost") != std::string::npos;
  EXPECT_TRUE(lost);
}

// Counts the pixels of `image` for which `is` holds.
template <typename Predicate>
int CountPixels(const render::Image& image, Predicate is) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) n += is(image.Pixel(x, y)) ? 1 : 0;
  }
  return n;
}
bool IsTherapistBlue(const uint8_t* p) { return p[2] > p[0] + 40 && p[2] > p[1] + 15; }
bool IsPatientRed(const uint8_t* p) { return p[0] > p[1] + 50 && p[0] > p[2] + 50; }

TEST(Service, DrawsTheKioskScreenIntoPngFilesEveryNthTick) {
  const auto dir = test::TempDir("service_png");
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nauto_start = true\ndone_s = 60\n"
      "[render]\nsink = \"png\"\npng_dir = \"frames\"\nwidth = 320\nheight = 180\n"
      "samples = 0\nevery_n_ticks = 15\n" +
          test_fixture::ShippedBodies() +
          test_fixture::ShippedProgram("hold_s = 1\nwait_s = 1\nrepetitions = 2\n"),
      30 * 40);
  Service service(options, nullptr);
  ASSERT_NE(service.display(), nullptr);
  ASSERT_EQ(service.Run(), 0);
  EXPECT_EQ(service.render_failures(), 0);
  EXPECT_EQ(service.display()->frames_shown(), options.max_ticks / 15);
  EXPECT_EQ(service.timings().Summary(Stage::kRender).samples, options.max_ticks / 15);

  // Two seconds into the first repetition: the blue therapist and the red patient.
  auto exercising = render::ReadPng((dir / "frames/frame_00006.png").string());
  ASSERT_TRUE(exercising.ok()) << exercising.error().Message();
  EXPECT_EQ(exercising->width, 320);
  EXPECT_GT(CountPixels(*exercising, IsTherapistBlue), 300);
  EXPECT_GT(CountPixels(*exercising, IsPatientRed), 300);
  // The last frame is the score screen: nobody on it.
  auto done = render::ReadPng((dir / "frames/frame_00079.png").string());
  ASSERT_TRUE(done.ok()) << done.error().Message();
  EXPECT_EQ(service.session().state(), SessionState::kDone);
  EXPECT_EQ(CountPixels(*done, IsPatientRed), 0);
}

// With [voice] on, the session is spoken into WAV files off the loop's thread: the virtual clock
// runs faster than speech, so most texts are replaced by newer ones, but the last, the session's
// end with its score, is always spoken.
TEST(Service, SpeaksTheSessionIntoWavFiles) {
  const auto dir = test::TempDir("service_voice");
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nauto_start = true\ndone_s = 60\n"
      "[voice]\nenabled = true\noutput = \"wav\"\nwav_dir = \"speech\"\nrate = 300\n" +
          test_fixture::ShippedProgram("hold_s = 0\nwait_s = 0\nrepetitions = 1\n"),
      30 * 20);
  Service service(options, nullptr);
  ASSERT_NE(service.speech(), nullptr);
  ASSERT_EQ(service.Run(), 0);
  ASSERT_EQ(service.session().state(), SessionState::kDone);
  service.speech()->Drain();
  EXPECT_GE(service.speech()->spoken(), 1);
  EXPECT_FALSE(service.speech()->TakeFailure().has_value());
  std::string last;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "speech")) {
    if (entry.path().extension() == ".txt" && entry.path().string() > last) {
      last = entry.path().string();
    }
  }
  ASSERT_FALSE(last.empty());
  std::ifstream in(last);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text.rfind("Well done! Your score is ", 0), 0u) << text;
}

// A unit without a sound card goes on silent after one line: the session is not stopped.
TEST(Service, NoAudioDeviceLeavesTheUnitSilentNotStopped) {
  const auto dir = test::TempDir("service_voice_alsa");
  const ServiceOptions options = test_fixture::VirtualService(
      dir, "[voice]\nenabled = true\nalsa_device = \"hw:97,0\"\n" + test_fixture::ShippedProgram(),
      30);
  Service service(options, nullptr);
  EXPECT_EQ(service.speech(), nullptr);
  EXPECT_EQ(service.Run(), 0);
}

// On the real clock the kiosk draws on a thread of its own: a second at 30 Hz with every tick
// rendered into PNG files leaves frames, the loop's render stage only builds and hands over.
TEST(Service, OnTheRealClockTheKioskDrawsOnItsOwnThread) {
  const auto dir = test::TempDir("service_render_thread");
  ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\nauto_start = true\n[render]\nsink = \"png\"\npng_dir = \"frames\"\n"
      "width = 320\nheight = 180\n" +
          test_fixture::ShippedBodies() + test_fixture::ShippedProgram(),
      30);
  options.clock = ClockKind::kMonotonic;
  Service service(options, nullptr);
  ASSERT_NE(service.display(), nullptr);
  EXPECT_NE(service.display()->Describe().find("own thread"), std::string::npos)
      << service.display()->Describe();
  ASSERT_EQ(service.Run(), 0);
  service.display()->Drain();
  EXPECT_EQ(service.display()->frames_shown() + service.display()->scenes_replaced(), 30);
  EXPECT_GT(service.display()->frames_shown(), 0);
  EXPECT_EQ(service.render_failures(), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames/frame_00000.png"));
}

// A body file that is missing, cut short or not glTF stops the start with "a device cannot be
// used" (69), naming the file; "capsules" needs no body file at all.
TEST(Service, ABadAvatarBodyStopsTheStartNamingTheFile) {
  const auto dir = test::TempDir("service_bad_body");
  std::filesystem::create_directories(dir / "people");
  test::WriteText((dir / "people/text_lowpoly.glb").string(), "glTF? no\n");
  test::WriteText((dir / "people/female_average_lowpoly.glb").string(), "glTF");
  for (const auto& [keys, file] :
       {std::pair{std::string("therapist_body = \"male_average\"\n"), "male_average_lowpoly.glb"},
        {"therapist_body = \"text\"\n", "text_lowpoly.glb"},
        {"", "female_average_lowpoly.glb"}}) {
    SCOPED_TRACE(keys);
    const ServiceOptions options = test_fixture::VirtualService(
        dir,
        "[render]\nsink = \"png\"\nwidth = 64\nheight = 64\nbodies = \"people\"\n" + keys +
            test_fixture::ShippedProgram(),
        1);
    try {
      Service service(options, nullptr);
      FAIL() << "the service started without its body file";
    } catch (const StartupError& e) {
      EXPECT_EQ(e.exit_status(), kExitUnavailable);
      EXPECT_NE(std::string(e.what()).find((dir / "people" / file).string()), std::string::npos)
          << e.what();
    }
  }
  const ServiceOptions capsules = test_fixture::VirtualService(
      dir,
      "[render]\nsink = \"png\"\nwidth = 64\nheight = 64\nbodies = \"people\"\n"
      "figure = \"capsules\"\n" +
          test_fixture::ShippedProgram(),
      1);
  Service service(capsules, nullptr);
  EXPECT_EQ(service.Run(), 0);
}

TEST(Service, ABadPngFolderStopsTheStartWithItsName) {
  const auto dir = test::TempDir("service_png_bad");
  test::WriteText((dir / "file").string(), "not a folder");
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[render]\nsink = \"png\"\npng_dir = \"file/frames\"\n" + test_fixture::ShippedBodies() +
          test_fixture::ShippedProgram(),
      0);
  try {
    Service service(options, nullptr);
    FAIL() << "the service started without its PNG folder";
  } catch (const StartupError& e) {
    EXPECT_EQ(e.exit_status(), kExitUnavailable);
    EXPECT_NE(std::string(e.what()).find((dir / "file/frames").string()), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vt::daemon

namespace vt::daemon {
namespace {

TEST(Service, AMissingDepthSensorIsSensorDisconnectedNotAFailedStart) {
  std::vector<std::string> uris;
  ASSERT_TRUE(hal::ListOpenNiDevices(&uris));
  if (!uris.empty()) GTEST_SKIP() << "a sensor is attached";
  const auto dir = test::TempDir("service_openni");
  const ServiceOptions options =
      test_fixture::VirtualService(dir,
                                   "[session]\nauto_start = true\ncountdown_s = 0\n"
                                   "[body_source]\nkind = \"openni\"\nuri = \"\"\n" +
                                       test_fixture::ShippedProgram(),
                                   30 * 3);
  Service service(options, nullptr);
  while (service.Step()) {
  }
  EXPECT_EQ(service.session().state(), SessionState::kSensorLost);
  EXPECT_NE(service.session().message().find("Sensor disconnected"), std::string::npos);
}

TEST(Service, HotplugEventsReachTheDepthSensorsBodySource) {
  hal::OpenNiBodySource source("");  // no sensor here: disconnected either way
  hal::BodyFrame frame;
  EXPECT_EQ(source.Poll(0.0, &frame), hal::SourceStatus::kDisconnected);
  const hal::UsbId xtion = hal::kDepthSensorIds[0];
  ForwardHotplugEvents({{true, xtion}}, &source);
  // Plugged in: the source tries again at once instead of after its reopen interval, and says
  // why it still cannot open.
  EXPECT_EQ(source.Poll(0.1, &frame), hal::SourceStatus::kDisconnected);
  EXPECT_FALSE(source.last_error().empty());
  ForwardHotplugEvents({{false, xtion}}, &source);
  EXPECT_EQ(source.Poll(0.2, &frame), hal::SourceStatus::kDisconnected);
  ForwardHotplugEvents({{false, xtion}}, nullptr);  // another source kind: only logged
}

}  // namespace
}  // namespace vt::daemon
