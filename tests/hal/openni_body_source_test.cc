// The OpenNI2 body source over a synthetic recording played by OpenNI2's file driver, and with
// no sensor at all (this machine).
#include "hal/openni_body_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"
#include "vision/depth_synthesis.h"
#include "vision/oni_writer.h"

namespace vt::hal {
namespace {

TEST(OpenNiBodySource, TracksARecordingThroughTheFileDriverThenEnds) {
  auto stream =
      motion::ReadSkeletonStreamCsvFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
  ASSERT_TRUE(stream.ok());
  motion::SkeletonStream placed = vision::PlaceBeforeSensor(*stream);
  const auto frames = vision::SynthesizeDepth(placed, {});
  const auto dir = test::TempDir("openni_body_source");
  const std::string path = (dir / "body.oni").string();
  ASSERT_TRUE(vision::WriteOniFile(path, frames, 30).ok());

  OpenNiBodySource source(path);
  BodyFrame frame;
  int new_frames = 0, polls = 0;
  SourceStatus status = SourceStatus::kNoNewFrame;
  double head_error = 0.0;
  const int head = placed.JointIndex("Head");
  // A deadline, not a poll budget: the file driver's thread is slower on a loaded machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (status != SourceStatus::kEnded && std::chrono::steady_clock::now() < deadline) {
    status = source.Poll(polls * 0.001, &frame);
    ++polls;
    ASSERT_NE(status, SourceStatus::kDisconnected) << source.Describe();
    if (status == SourceStatus::kNewFrame) {
      head_error += (frame.positions[4] - placed.position(new_frames, head)).norm();
      ++new_frames;
    }
    if (status == SourceStatus::kNoPerson) ++new_frames;
    // The file driver delivers on its own thread: let it run when nothing was waiting.
    if (status == SourceStatus::kNoNewFrame)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::printf("%d polls, %d frames, %d skipped\n", polls, new_frames, source.skipped_frames());
  EXPECT_EQ(status, SourceStatus::kEnded);
  // On a loaded machine the file driver may drop a frame the reader was slow to take (CI once
  // lost the 62nd of 63 and, counting frames instead of reading their numbers, never ended).
  EXPECT_EQ(new_frames + source.skipped_frames(), placed.frame_count());
  EXPECT_LE(source.skipped_frames(), placed.frame_count() / 10);
  EXPECT_LT(head_error / std::max(new_frames, 1), 0.25);
  EXPECT_EQ(source.joint_names().front(), "SpineBase");
}

TEST(OpenNiBodySource, WithoutSensorIsDisconnectedAndSaysWhy) {
  std::vector<std::string> uris;
  ASSERT_TRUE(ListOpenNiDevices(&uris));
  if (!uris.empty()) GTEST_SKIP() << "a sensor is attached";
  OpenNiBodySource source("");
  BodyFrame frame;
  EXPECT_EQ(source.Poll(0.0, &frame), SourceStatus::kDisconnected);
  EXPECT_FALSE(source.last_error().empty());
  EXPECT_NE(source.Describe().find("first sensor"), std::string::npos) << source.Describe();
  // Retries no more than once per reopen interval, and still says disconnected.
  EXPECT_EQ(source.Poll(0.5, &frame), SourceStatus::kDisconnected);
  source.OnUnplugged();
  source.OnPlugged();
  EXPECT_EQ(source.Poll(0.6, &frame), SourceStatus::kDisconnected);
}

}  // namespace
}  // namespace vt::hal
