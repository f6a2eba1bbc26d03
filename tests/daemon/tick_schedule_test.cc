#include "daemon/core/tick_schedule.h"

#include <gtest/gtest.h>

#include "daemon/core/clock.h"
#include "daemon/core/stage_timing.h"

namespace vt::daemon {
namespace {

TEST(TickSchedule, DeadlinesAreOnePeriodApartWhenTicksAreShort) {
  TickSchedule s = StartSchedule(10.0, 30.0);
  EXPECT_EQ(s.next_deadline_s, 10.0);
  EXPECT_EQ(AdvanceSchedule(&s, 10.001), 0);
  EXPECT_NEAR(s.next_deadline_s, 10.0 + 1.0 / 30, 1e-12);
  EXPECT_EQ(AdvanceSchedule(&s, s.next_deadline_s + 0.001), 0);
  EXPECT_NEAR(s.next_deadline_s, 10.0 + 2.0 / 30, 1e-12);
  EXPECT_EQ(s.overruns, 0);
}

TEST(TickSchedule, AnOverrunSkipsWholePeriodsAndCountsThem) {
  TickSchedule s = StartSchedule(0.0, 10.0);  // 100 ms periods
  // The tick at 0 ran until 0.35 s: the deadlines at 0.1, 0.2 and 0.3 are skipped.
  EXPECT_EQ(AdvanceSchedule(&s, 0.35), 3);
  EXPECT_NEAR(s.next_deadline_s, 0.4, 1e-12);
  EXPECT_EQ(s.skipped_periods, 3);
  EXPECT_EQ(s.overruns, 1);
  // The grid stays aligned to the start: no drift.
  EXPECT_EQ(AdvanceSchedule(&s, 0.41), 0);
  EXPECT_NEAR(s.next_deadline_s, 0.5, 1e-12);
}

TEST(VirtualClock, MovesOnlyWhenSleptAndNeverBack) {
  VirtualClock clock(5.0);
  EXPECT_EQ(clock.Now(), 5.0);
  clock.SleepUntil(7.5);
  EXPECT_EQ(clock.Now(), 7.5);
  clock.SleepUntil(6.0);
  EXPECT_EQ(clock.Now(), 7.5);
  EXPECT_EQ(clock.kind(), ClockKind::kVirtual);
}

TEST(MonotonicClock, SleepsToAnAbsoluteDeadline) {
  MonotonicClock clock;
  const double start = clock.Now();
  clock.SleepUntil(start + 0.02);
  EXPECT_GE(clock.Now(), start + 0.02);
}

TEST(StageTimings, SummarisesPercentilesOverTheWindowAndTheMaxOverAll) {
  StageTimings timings;
  for (int i = 1; i <= 100; ++i) timings.Record(Stage::kMetrics, i * 1e-6);
  const TimingSummary s = timings.Summary(Stage::kMetrics);
  EXPECT_EQ(s.samples, 100);
  EXPECT_NEAR(s.p50_s, 50e-6, 1e-12);
  EXPECT_NEAR(s.p99_s, 99e-6, 1e-12);
  EXPECT_NEAR(s.max_s, 100e-6, 1e-12);
  EXPECT_EQ(timings.Summary(Stage::kRender).samples, 0);
  EXPECT_NE(timings.Report().find("metrics p50 50 us p99 99 us max 100 us"), std::string::npos)
      << timings.Report();
  for (int i = 0; i < StageTimings::kWindow; ++i) timings.Record(Stage::kMetrics, 1e-6);
  EXPECT_NEAR(timings.Summary(Stage::kMetrics).p99_s, 1e-6, 1e-12);  // the window moved on
  EXPECT_NEAR(timings.Summary(Stage::kMetrics).max_s, 100e-6, 1e-12);
}

TEST(StageTimings, StartOverForgetsEverySample) {
  StageTimings timings;
  for (int i = 1; i <= 100; ++i) timings.Record(Stage::kCapture, i * 1e-3);  // a slow start-up
  timings.Reset();
  EXPECT_EQ(timings.Summary(Stage::kCapture).samples, 0);
  EXPECT_EQ(timings.Report(), "");
  for (int i = 0; i < 10; ++i) timings.Record(Stage::kCapture, 2e-6);
  const TimingSummary s = timings.Summary(Stage::kCapture);
  EXPECT_EQ(s.samples, 10);
  // Neither the percentiles nor the max remember what came before.
  EXPECT_NEAR(s.p99_s, 2e-6, 1e-12);
  EXPECT_NEAR(s.max_s, 2e-6, 1e-12);
}

}  // namespace
}  // namespace vt::daemon
