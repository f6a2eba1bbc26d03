#include "hal/replay_body_source.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::hal {
namespace {

constexpr double kFps = 10.0;
constexpr int kFrames = 10;
// The fixture's frames are 0.1 s apart, so one pass of it (span + one interval) lasts 1 s.
constexpr double kPassS = 1.0;
constexpr double kTimeTolerance = 1e-9;

// A 10-frame, 10 Hz recording of three joints; in frame i every joint sits at x = i, so a
// delivered frame tells which one it is. Frames listed in `untracked_frames` track nothing.
motion::SkeletonStream NumberedStream(const std::vector<int>& untracked_frames = {}) {
  motion::SkeletonStream stream;
  stream.joint_names = {"ShoulderRight", "ElbowRight", "WristRight"};
  stream.metadata = {{"fps", "10"}};
  for (int i = 0; i < kFrames; ++i) {
    const auto x = static_cast<double>(i);
    const bool untracked =
        std::find(untracked_frames.begin(), untracked_frames.end(), i) != untracked_frames.end();
    stream.AppendFrame(i / kFps, {{x, 1.0, 2.0}, {x, 0.8, 2.0}, {x, 0.6, 2.0}},
                       std::vector<uint8_t>(3, untracked ? 0 : 1));
  }
  return stream;
}

// Which fixture frame `frame` holds (its x coordinate).
int FrameIndex(const BodyFrame& frame) {
  return static_cast<int>(std::lround(frame.positions[0].x()));
}

std::string WriteTempFile(const std::string& test_name, const std::string& text) {
  const auto path = (test::TempDir(test_name) / "recording.csv").string();
  std::ofstream(path) << text;
  return path;
}

TEST(ReplayBodySource, RejectsAStreamWhosePositionsDoNotMatchItsFrames) {
  motion::SkeletonStream stream = NumberedStream();
  stream.positions.pop_back();
  EXPECT_THROW(ReplayBodySource{stream}, std::invalid_argument);
}

TEST(ReplayBodySource, RejectsTimesThatDoNotIncrease) {
  motion::SkeletonStream stream = NumberedStream();
  stream.times[5] = stream.times[4];
  EXPECT_THROW(ReplayBodySource{stream}, std::invalid_argument);
}

TEST(ReplayBodySource, RejectsANonFiniteStartOffset) {
  EXPECT_THROW(ReplayBodySource(NumberedStream(),
                                {.start_offset_s = std::numeric_limits<double>::quiet_NaN()}),
               std::invalid_argument);
}

TEST(ReplayBodySource, AnEmptyStreamHasEndedAtOnce) {
  motion::SkeletonStream stream;
  stream.joint_names = {"Head"};
  ReplayBodySource source(stream, {.loop = true});
  BodyFrame frame;
  EXPECT_EQ(source.Poll(0.0, &frame), SourceStatus::kEnded);
}

TEST(ReplayBodySource, NamesEveryStatus) {
  EXPECT_EQ(SourceStatusName(SourceStatus::kNewFrame), "new-frame");
  EXPECT_EQ(SourceStatusName(SourceStatus::kNoNewFrame), "no-new-frame");
  EXPECT_EQ(SourceStatusName(SourceStatus::kNoPerson), "no-person");
  EXPECT_EQ(SourceStatusName(SourceStatus::kEnded), "ended");
  EXPECT_EQ(SourceStatusName(SourceStatus::kDisconnected), "disconnected");
}

TEST(ReplayBodySource, ReportsTheStreamsJointNamesAndDescribesItself) {
  ReplayBodySource source(NumberedStream(), {.loop = true}, "fixture.csv");
  EXPECT_EQ(source.joint_names(),
            (std::vector<std::string>{"ShoulderRight", "ElbowRight", "WristRight"}));
  EXPECT_EQ(source.Describe(), "replay of fixture.csv (10 frames, 1.00 s, looping)");
}

TEST(ReplayBodySource, DeliversTheNewestFrameAtOrBeforeNow) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  // The first Poll maps the recording's start to 100 s.
  ASSERT_EQ(source.Poll(100.0, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 0);
  EXPECT_NEAR(frame.time_s, 0.0, kTimeTolerance);
  ASSERT_EQ(frame.positions.size(), 3u);
  ASSERT_EQ(frame.tracked, (std::vector<uint8_t>{1, 1, 1}));
  EXPECT_TRUE(test::Near(frame.positions[1], {0.0, 0.8, 2.0}, 1e-12));

  ASSERT_EQ(source.Poll(100.15, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 1);
  EXPECT_NEAR(frame.time_s, 0.1, kTimeTolerance);
  ASSERT_EQ(source.Poll(100.2, &frame), SourceStatus::kNewFrame);  // Exactly on its time.
  EXPECT_EQ(FrameIndex(frame), 2);
  EXPECT_EQ(source.dropped_frames(), 0);
}

TEST(ReplayBodySource, ReportsNoNewFrameUntilTheNextFrameIsDueAndLeavesTheFrameAlone) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  frame.time_s = -1.0;
  EXPECT_EQ(source.Poll(0.0, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(0.05, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(frame.time_s, -1.0);
  ASSERT_EQ(source.Poll(0.1, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 1);
}

TEST(ReplayBodySource, SkipsToTheNewestFrameOnAJumpAndCountsTheDropped) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(source.Poll(0.75, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 7);
  EXPECT_EQ(source.dropped_frames(), 6);  // Frames 1..6.
  ASSERT_EQ(source.Poll(0.8, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 8);
  EXPECT_EQ(source.dropped_frames(), 6);
}

TEST(ReplayBodySource, TreatsTimeGoingBackwardsAsNoNewFrame) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  ASSERT_EQ(source.Poll(10.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(source.Poll(10.5, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(source.Poll(10.2, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(3.0, &frame), SourceStatus::kNoNewFrame);  // Before the start.
  EXPECT_EQ(source.Poll(-1e300, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(std::numeric_limits<double>::quiet_NaN(), &frame),
            SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(std::numeric_limits<double>::infinity(), &frame),
            SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(10.0, nullptr), SourceStatus::kNoNewFrame);
  // Once the clock passes the last delivered frame again, replay goes on from there.
  ASSERT_EQ(source.Poll(10.6, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 6);
  EXPECT_EQ(source.dropped_frames(), 4);  // Frames 1..4, skipped by the first jump.
}

TEST(ReplayBodySource, EndsAfterTheLastFrameHasBeenDeliveredAndItsIntervalIsOver) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  for (int tick = 0; tick < kFrames; ++tick) {
    ASSERT_EQ(source.Poll(tick / kFps, &frame), SourceStatus::kNewFrame) << "tick " << tick;
  }
  EXPECT_EQ(FrameIndex(frame), 9);
  EXPECT_EQ(source.Poll(0.95, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(1.0, &frame), SourceStatus::kEnded);
  EXPECT_EQ(source.Poll(60.0, &frame), SourceStatus::kEnded);
  EXPECT_EQ(source.Poll(0.5, &frame), SourceStatus::kNoNewFrame);  // Backwards again.
  EXPECT_EQ(source.dropped_frames(), 0);
}

TEST(ReplayBodySource, DeliversTheLastFrameBeforeEndingWhenTheClockJumpsPastTheEnd) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(source.Poll(50.0, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 9);
  EXPECT_EQ(source.dropped_frames(), 8);
  EXPECT_EQ(source.Poll(50.0, &frame), SourceStatus::kEnded);
}

TEST(ReplayBodySource, LoopsSeamlesslyWithTimeContinuingAcrossTheWrap) {
  ReplayBodySource source(NumberedStream(), {.loop = true});
  BodyFrame frame;
  double previous_time_s = -1.0;
  for (int tick = 0; tick < 3 * kFrames + 5; ++tick) {
    ASSERT_EQ(source.Poll(7.0 + tick / kFps, &frame), SourceStatus::kNewFrame) << "tick " << tick;
    EXPECT_EQ(FrameIndex(frame), tick % kFrames) << "tick " << tick;
    EXPECT_NEAR(frame.time_s, tick / kFps, kTimeTolerance) << "tick " << tick;
    EXPECT_GT(frame.time_s, previous_time_s);
    previous_time_s = frame.time_s;
  }
  EXPECT_EQ(source.dropped_frames(), 0);
}

TEST(ReplayBodySource, CountsFramesDroppedAcrossALoopsWrap) {
  ReplayBodySource source(NumberedStream(), {.loop = true});
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(source.Poll(2 * kPassS + 0.35, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 3);
  EXPECT_NEAR(frame.time_s, 2.3, kTimeTolerance);
  EXPECT_EQ(source.dropped_frames(), 22);  // Sequence numbers 1..22.
}

TEST(ReplayBodySource, SurvivesAnAbsurdClockJumpWhileLooping) {
  ReplayBodySource source(NumberedStream(), {.loop = true});
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(source.Poll(1e300, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(source.dropped_frames(), INT_MAX);
  EXPECT_EQ(source.Poll(2e300, &frame), SourceStatus::kNoNewFrame);
}

TEST(ReplayBodySource, ReportsNoPersonForAFrameWithNoTrackedJoint) {
  ReplayBodySource source(NumberedStream({1}));
  BodyFrame frame;
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(source.Poll(0.1, &frame), SourceStatus::kNoPerson);
  EXPECT_EQ(frame.tracked, (std::vector<uint8_t>{0, 0, 0}));
  EXPECT_NEAR(frame.time_s, 0.1, kTimeTolerance);
  EXPECT_EQ(source.Poll(0.15, &frame), SourceStatus::kNoNewFrame);
  ASSERT_EQ(source.Poll(0.2, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 2);
}

TEST(ReplayBodySource, StartsPartWayThroughWithAStartOffsetWithoutCountingDrops) {
  ReplayBodySource source(NumberedStream(), {.start_offset_s = 0.5});
  BodyFrame frame;
  ASSERT_EQ(source.Poll(20.0, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 5);
  EXPECT_NEAR(frame.time_s, 0.5, kTimeTolerance);
  ASSERT_EQ(source.Poll(20.1, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 6);
  EXPECT_EQ(source.dropped_frames(), 0);
}

TEST(ReplayBodySource, DelaysTheFirstFrameByANegativeStartOffset) {
  ReplayBodySource source(NumberedStream(), {.start_offset_s = -0.5});
  BodyFrame frame;
  EXPECT_EQ(source.Poll(0.0, &frame), SourceStatus::kNoNewFrame);
  EXPECT_EQ(source.Poll(0.4, &frame), SourceStatus::kNoNewFrame);
  ASSERT_EQ(source.Poll(0.5, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 0);
  EXPECT_EQ(source.dropped_frames(), 0);
}

TEST(ReplayBodySource, ResizesAFrameOnceAndThenReusesItsStorage) {
  ReplayBodySource source(NumberedStream());
  BodyFrame frame;
  frame.positions.resize(7);  // The wrong size: replaced by the source's joint count.
  ASSERT_EQ(source.Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ(frame.positions.size(), 3u);
  ASSERT_EQ(frame.tracked.size(), 3u);
  const Eigen::Vector3d* positions = frame.positions.data();
  const uint8_t* tracked = frame.tracked.data();
  for (int tick = 1; tick < kFrames; ++tick) {
    ASSERT_EQ(source.Poll(tick / kFps, &frame), SourceStatus::kNewFrame);
    EXPECT_EQ(frame.positions.data(), positions);
    EXPECT_EQ(frame.tracked.data(), tracked);
  }
}

TEST(ReplayBodySource, OpenReturnsTheErrorNamingAMissingFile) {
  const std::string path = test::TempDir("replay_missing").string() + "/no_such_recording.csv";
  const auto source = ReplayBodySource::Open(path);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.error().file, path);
  EXPECT_NE(source.error().Message().find(path), std::string::npos);
}

TEST(ReplayBodySource, OpenReturnsTheFileLineAndReasonOfAMalformedCsv) {
  const std::string path = WriteTempFile("replay_malformed",
                                         "# format: skeleton-stream-csv 1\n"
                                         "t,Head.x,Head.y,Head.z\n"
                                         "0.000,0.1,0.2,2.0\n"
                                         "0.033,0.1,oops,2.0\n");
  const auto source = ReplayBodySource::Open(path);
  ASSERT_FALSE(source.ok());
  // Exactly what the reader says: the replay adds nothing and loses nothing.
  const auto expected = motion::ReadSkeletonStreamCsvFile(path);
  ASSERT_FALSE(expected.ok());
  EXPECT_EQ(source.error().file, path);
  EXPECT_EQ(source.error().line, 4);
  EXPECT_EQ(source.error().reason, expected.error().reason);
  EXPECT_FALSE(source.error().reason.empty());
}

TEST(ReplayBodySource, OpenReplaysAWrittenRecording) {
  const std::string path =
      WriteTempFile("replay_written", motion::FormatSkeletonStreamCsv(NumberedStream()));
  auto source = ReplayBodySource::Open(path, {.loop = true});
  ASSERT_TRUE(source.ok()) << source.error().Message();
  EXPECT_EQ((*source)->Describe(), "replay of " + path + " (10 frames, 1.00 s, looping)");
  BodyFrame frame;
  ASSERT_EQ((*source)->Poll(0.0, &frame), SourceStatus::kNewFrame);
  ASSERT_EQ((*source)->Poll(0.3, &frame), SourceStatus::kNewFrame);
  EXPECT_EQ(FrameIndex(frame), 3);
}

TEST(ReplayBodySource, ReplaysTheKimoreRecordingAt30HzTicksWithNoFrameDropped) {
  const std::string path = test::SharedData("kimore_es1_p1.csv");
  auto opened = ReplayBodySource::Open(path);
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  ReplayBodySource& source = **opened;
  const motion::SkeletonStream& stream = source.stream();
  ASSERT_EQ(stream.frame_count(), 505);
  ASSERT_EQ(source.joint_names().size(), 25u);

  // The file stamps t = frame / 30 rounded to the millisecond, so some frames are stamped a
  // fraction of a millisecond after the tick that should deliver them.
  constexpr double kTickS = 1.0 / 30.0;
  BodyFrame frame;
  for (int tick = 0; tick < stream.frame_count(); ++tick) {
    const SourceStatus status = source.Poll(1000.0 + tick * kTickS, &frame);
    ASSERT_TRUE(status == SourceStatus::kNewFrame || status == SourceStatus::kNoPerson)
        << "tick " << tick << ": " << SourceStatusName(status);
    ASSERT_EQ(frame.time_s, stream.times[tick]) << "tick " << tick;
    for (int joint = 0; joint < stream.joint_count(); ++joint) {
      ASSERT_EQ(frame.tracked[joint] != 0, stream.is_tracked(tick, joint));
      ASSERT_EQ(frame.positions[joint], stream.position(tick, joint));
    }
  }
  EXPECT_EQ(source.dropped_frames(), 0);
  EXPECT_EQ(source.Poll(1000.0 + stream.frame_count() * kTickS, &frame), SourceStatus::kEnded);
}

}  // namespace
}  // namespace vt::hal
