#include "daemon/core/frame_plausibility.h"

#include <gtest/gtest.h>

#include <limits>

namespace vt::daemon {
namespace {

constexpr double kDt = 1.0 / 30;

// Two joints at rest 1 m apart, both tracked, at `time_s`.
hal::BodyFrame Frame(double time_s, double x0 = 0.0, double x1 = 1.0) {
  hal::BodyFrame frame;
  frame.time_s = time_s;
  frame.positions = {Eigen::Vector3d(x0, 1.0, 2.0), Eigen::Vector3d(x1, 1.0, 2.0)};
  frame.tracked = {1, 1};
  return frame;
}

TEST(FramePlausibility, RefusesFramesOfTheWrongShapeOrWithNonFiniteTrackedJoints) {
  FramePlausibility check;
  hal::BodyFrame bad = Frame(0);
  bad.tracked.pop_back();
  EXPECT_EQ(check.Check(bad), FrameFault::kWrongSize);
  hal::BodyFrame nan = Frame(0);
  nan.positions[1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check.Check(nan), FrameFault::kNonFinite);
  hal::BodyFrame inf = Frame(0);
  inf.positions[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check.Check(inf), FrameFault::kNonFinite);
  EXPECT_EQ(check.Check(Frame(std::numeric_limits<double>::quiet_NaN())), FrameFault::kNonFinite);
  // An untracked joint's position is meaningless (hal/body_frame.h): not checked.
  nan.tracked[1] = 0;
  EXPECT_EQ(check.Check(nan), FrameFault::kNone);
  EXPECT_EQ(check.discarded(FrameFault::kWrongSize), 1);
  EXPECT_EQ(check.discarded(FrameFault::kNonFinite), 3);
  EXPECT_EQ(check.discarded_total(), 4);
  EXPECT_EQ(check.accepted(), 1);
  EXPECT_EQ(check.DescribeDiscards(), "body frames discarded 4 (wrong-size 1, non-finite 3)");
}

TEST(FramePlausibility, DescribesNothingBeforeADiscard) {
  FramePlausibility check;
  EXPECT_EQ(check.DescribeDiscards(), "");
  EXPECT_EQ(check.Check(Frame(0)), FrameFault::kNone);
  EXPECT_EQ(check.DescribeDiscards(), "");
}

TEST(FramePlausibility, RefusesTimesThatStallOrGoBackAndTakesAClockThatStartedOver) {
  FramePlausibility check;
  EXPECT_EQ(check.Check(Frame(10.0)), FrameFault::kNone);
  EXPECT_EQ(check.Check(Frame(10.0)), FrameFault::kTimeStalled);
  EXPECT_EQ(check.Check(Frame(9.5)), FrameFault::kTimeBackwards);
  EXPECT_EQ(check.Check(Frame(10.0 + kDt)), FrameFault::kNone);
  // A second or more back: the device's clock started over.
  EXPECT_EQ(check.Check(Frame(0.0)), FrameFault::kNone);
  EXPECT_EQ(check.Check(Frame(kDt)), FrameFault::kNone);
  EXPECT_EQ(check.discarded(FrameFault::kTimeStalled), 1);
  EXPECT_EQ(check.discarded(FrameFault::kTimeBackwards), 1);
}

TEST(FramePlausibility, RefusesAJointFasterThanTenMetresASecond) {
  FramePlausibility check;
  EXPECT_EQ(check.Check(Frame(0)), FrameFault::kNone);
  // 0.3 m in one frame interval is 9 m/s: a fast arm, kept.
  EXPECT_EQ(check.Check(Frame(kDt, 0.0, 1.3)), FrameFault::kNone);
  // 3 m in one frame interval: 90 m/s.
  EXPECT_EQ(check.Check(Frame(2 * kDt, 0.0, 4.3)), FrameFault::kJump);
  // Back where it was: compared with the last accepted frame, fine.
  EXPECT_EQ(check.Check(Frame(3 * kDt, 0.0, 1.3)), FrameFault::kNone);
  // A tiny time step does not make noise a jump: it counts as one frame interval.
  EXPECT_EQ(check.Check(Frame(3 * kDt + 1e-4, 0.02, 1.3)), FrameFault::kNone);
  EXPECT_EQ(check.discarded(FrameFault::kJump), 1);
}

TEST(FramePlausibility, ATrackerThatRelocksElsewhereIsFollowedAfterThreeAgreeingFrames) {
  FramePlausibility check;
  EXPECT_EQ(check.Check(Frame(0)), FrameFault::kNone);
  // The joints are 2.9 m away from now on, moving a little: the first two frames are discarded,
  // the third, agreeing with them, is taken.
  EXPECT_EQ(check.Check(Frame(1 * kDt, 2.90, 3.9)), FrameFault::kJump);
  EXPECT_EQ(check.Check(Frame(2 * kDt, 2.91, 3.9)), FrameFault::kJump);
  EXPECT_EQ(check.Check(Frame(3 * kDt, 2.92, 3.9)), FrameFault::kNone);
  EXPECT_EQ(check.Check(Frame(4 * kDt, 2.93, 3.9)), FrameFault::kNone);
  EXPECT_EQ(check.discarded(FrameFault::kJump), 2);
}

TEST(FramePlausibility, ABadFirstFrameDoesNotLockOutTheGoodOnes) {
  FramePlausibility check;
  // The first frame has a wrist 3 m off; the person's real frames follow, one in five spiking
  // the same way. Without the relock the spikes would agree with the first frame and win.
  EXPECT_EQ(check.Check(Frame(0, 0.0, 4.0)), FrameFault::kNone);
  int discarded = 0;
  for (int i = 1; i <= 30; ++i) {
    const bool spike = i % 5 == 0;
    const FrameFault fault = check.Check(Frame(i * kDt, 0.0, spike ? 4.0 : 1.0));
    if (fault != FrameFault::kNone) {
      EXPECT_EQ(fault, FrameFault::kJump);
      ++discarded;
    }
    if (spike || i > 3) {
      EXPECT_EQ(fault == FrameFault::kJump, spike) << "frame " << i;
    }
  }
  EXPECT_EQ(discarded, 2 + 6);  // frames 1 and 2, then every spike
}

TEST(FramePlausibility, SpikesEveryOtherFrameAreAllDiscarded) {
  FramePlausibility check;
  for (int i = 0; i < 40; ++i) {
    const bool spike = i % 2 == 1;
    EXPECT_EQ(check.Check(Frame(i * kDt, spike ? -3.0 : 0.0)),
              spike ? FrameFault::kJump : FrameFault::kNone)
        << "frame " << i;
  }
}

TEST(FramePlausibility, AJointNotSeenForAWhileIsComparedOverThatWhile) {
  FramePlausibility check;
  EXPECT_EQ(check.Check(Frame(0)), FrameFault::kNone);
  hal::BodyFrame lost = Frame(kDt);
  lost.tracked[1] = 0;
  for (int i = 1; i <= 15; ++i) {
    lost.time_s = i * kDt;
    EXPECT_EQ(check.Check(lost), FrameFault::kNone);
  }
  // Seen again 2 m away half a second later: 4 m/s.
  EXPECT_EQ(check.Check(Frame(16 * kDt, 0.0, 3.0)), FrameFault::kNone);
}

TEST(FramePlausibility, ResetForgetsTheReferencesButKeepsTheCounts) {
  FramePlausibility check;
  EXPECT_EQ(check.Check(Frame(5.0)), FrameFault::kNone);
  EXPECT_EQ(check.Check(Frame(5.0)), FrameFault::kTimeStalled);
  check.Reset();
  EXPECT_EQ(check.Check(Frame(5.0, 3.0, 4.0)), FrameFault::kNone);
  EXPECT_EQ(check.discarded_total(), 1);
  // Another source with other joints: nothing to compare with.
  hal::BodyFrame three = Frame(6.0);
  three.positions.push_back(Eigen::Vector3d::Zero());
  three.tracked.push_back(1);
  EXPECT_EQ(check.Check(three), FrameFault::kNone);
}

}  // namespace
}  // namespace vt::daemon
