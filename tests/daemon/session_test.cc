// The session state machine on the shipped configuration and exercise, with a simulated patient
// driven by the session as the service does it (no devices, no database).
#include "daemon/core/session.h"

#include <gtest/gtest.h>

#include "session_fixture.h"

namespace vt::daemon {
namespace {

TEST_F(SessionTest, AWholeProgramFromStartToTheScoreScreenAndBackToIdle) {
  Run(1.0);
  EXPECT_EQ(session_->state(), SessionState::kIdle);
  EXPECT_EQ(session_->message(), "Press START to begin: Shoulder abduction");
  Tick({Press(hal::Button::kStart)});
  EXPECT_EQ(session_->state(), SessionState::kCountdown);
  EXPECT_EQ(session_->message(), "Get ready: 3");
  RunUntil(SessionState::kExercise);
  EXPECT_NE(session_->message().find("repetition 1 of 5"), std::string::npos)
      << session_->message();
  RunUntil(SessionState::kDone);
  ASSERT_EQ(session_->state(), SessionState::kDone);
  EXPECT_EQ(recorder_.sessions, 1);
  EXPECT_EQ(recorder_.exercises, 1);
  ASSERT_EQ(recorder_.repetitions.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(recorder_.repetitions[i].index, i);
    EXPECT_GE(recorder_.repetitions[i].metrics.score, 85);
  }
  ASSERT_EQ(recorder_.ends.size(), 1u);
  EXPECT_EQ(recorder_.ends[0].status, SessionStatus::kCompleted);
  EXPECT_NE(recorder_.ends[0].summary.find("5 of 5 repetitions"), std::string::npos);
  EXPECT_GT(timings_.Summary(Stage::kMetrics).samples, 100);
  Run(config_.session.done_s + 0.1);
  EXPECT_EQ(session_->state(), SessionState::kIdle);
}

TEST_F(SessionTest, StopPausesAndDropsTheRepetitionInProgressAndALongStopEnds) {
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  Run(1.0);  // a second into repetition 1
  Tick({Press(hal::Button::kStop)});
  EXPECT_EQ(session_->state(), SessionState::kPaused);
  Run(5.0);
  EXPECT_EQ(session_->state(), SessionState::kPaused);
  EXPECT_TRUE(recorder_.repetitions.empty());
  Tick({Press(hal::Button::kStart)});
  EXPECT_EQ(session_->state(), SessionState::kCountdown);
  RunUntil(SessionState::kExercise);
  for (double end = now_ + 60; now_ < end && recorder_.repetitions.empty();) Tick();
  ASSERT_EQ(recorder_.repetitions.size(), 1u);
  EXPECT_EQ(recorder_.repetitions[0].index, 0);  // played again, from its start
  Tick({Press(hal::Button::kStop, hal::PressKind::kLong)});
  EXPECT_EQ(session_->state(), SessionState::kDone);
  ASSERT_EQ(recorder_.ends.size(), 1u);
  EXPECT_EQ(recorder_.ends[0].status, SessionStatus::kStopped);
}

TEST_F(SessionTest, NobodyInViewInterruptsAndThePatientComingBackResumes) {
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  Run(2.0, hal::SourceStatus::kNoPerson);
  EXPECT_EQ(session_->state(), SessionState::kNoPerson);
  EXPECT_EQ(session_->message(), "Please step into view");
  RunUntil(SessionState::kExercise);
  EXPECT_EQ(session_->state(), SessionState::kExercise);
  RunUntil(SessionState::kDone);
  EXPECT_EQ(recorder_.repetitions.size(), 5u);
  EXPECT_EQ(recorder_.ends.at(0).status, SessionStatus::kCompleted);
}

TEST_F(SessionTest, ASensorThatFailsMidSessionPausesItAndItResumesWhenTheSensorReturns) {
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  for (double end = now_ + 60; now_ < end && recorder_.repetitions.size() < 2;) Tick();
  ASSERT_EQ(recorder_.repetitions.size(), 2u);
  Run(1.0);
  Run(3.0, hal::SourceStatus::kDisconnected);
  EXPECT_EQ(session_->state(), SessionState::kSensorLost);
  EXPECT_EQ(session_->message(), "Sensor disconnected: reconnecting");
  EXPECT_EQ(recorder_.repetitions.size(), 2u);
  RunUntil(SessionState::kExercise);
  RunUntil(SessionState::kDone);
  ASSERT_EQ(recorder_.repetitions.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(recorder_.repetitions[i].index, i);
  int faults = 0;
  for (const std::string& e : recorder_.events) faults += e.rfind("fault: ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(faults, 2);  // lost, back
}

TEST_F(SessionTest, EachExerciseIsPreparedOnceAndSharedWithThePatient) {
  auto shared = exercises_.Get(config_.program.exercises[0].entry);
  ASSERT_TRUE(shared.ok());
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kDone);
  ASSERT_EQ(session_->state(), SessionState::kDone);
  // Every cue showed the one instance the patient was made from: nothing was loaded again.
  ASSERT_EQ(cued_.size(), recorder_.repetitions.size());
  for (const motion::PreparedExercise* cued : cued_) EXPECT_EQ(cued, shared->get());
  EXPECT_EQ(exercises_.size(), 1u);
  // A second session uses it again.
  Run(config_.session.done_s + 0.1);
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  ASSERT_FALSE(cued_.empty());
  EXPECT_EQ(cued_.back(), shared->get());
  EXPECT_EQ(exercises_.size(), 1u);
}

TEST_F(SessionTest, AutoStartBeginsWithoutAButton) {
  config_.session.auto_start = true;
  session_ = std::make_unique<Session>(config_, ClockKind::kVirtual, &recorder_, nullptr);
  Tick();
  EXPECT_EQ(session_->state(), SessionState::kCountdown);
  EXPECT_FALSE(session_->Reconfigure(config_));  // not during a session
}

}  // namespace
}  // namespace vt::daemon
