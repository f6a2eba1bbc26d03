#include "motion/adaptation.h"

#include <gtest/gtest.h>

namespace vt::motion {
namespace {

RepetitionMetrics Good() {
  RepetitionMetrics m;
  m.valid = true;
  m.trajectory_m = 0.02;
  m.trajectory_score = 0.92;
  m.apex_m = 0.01;
  m.hold_m = 0.03;
  m.hold_completion = 1.0;
  m.reached_amplitude = 0.9;
  return m;
}

TEST(AmplitudePolicy, LowersTowardWhatWasReachedWithinTheStepAndTheFloor) {
  const AmplitudeAdaptationSettings s;  // compliance 0.06 m, floor 75 %, step down <= 0.10
  AmplitudePolicy policy(s);
  RepetitionMetrics m = Good();
  m.apex_m = 0.2;
  m.reached_amplitude = 0.85;
  EXPECT_NEAR(policy.Next(m, 0.9, 0.9).value, 0.85, 1e-12);  // to the reached amplitude
  m.reached_amplitude = 0.3;
  EXPECT_NEAR(policy.Next(m, 0.9, 0.9).value, 0.81, 1e-12);  // at most max_step_down
  EXPECT_NEAR(policy.Next(m, 0.7, 0.9).value, 0.675, 1e-12);  // never below 75 %
  m.reached_amplitude = 0.95;  // far from the apex but not short of it: still lowered a little
  EXPECT_NEAR(policy.Next(m, 0.9, 0.9).value, 0.855, 1e-12);
  EXPECT_FALSE(policy.Next(m, 0.9, 0.9).reason.empty());
}

TEST(AmplitudePolicy, RaisesBackTowardThePrescriptionWhenTheReducedTargetIsReached) {
  AmplitudePolicy policy({});
  EXPECT_NEAR(policy.Next(Good(), 0.72, 0.9).value, 0.765, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 0.88, 0.9).value, 0.9, 1e-12);
  EXPECT_EQ(policy.Next(Good(), 0.9, 0.9).value, 0.9);
  EXPECT_TRUE(policy.Next(Good(), 0.9, 0.9).reason.empty());
}

TEST(HoldPolicy, ShortensWhenThePostureDriftsAndLengthensBackGradually) {
  HoldPolicy policy({});  // threshold 0.10 m, x0.75, floor 25 %, +15 %
  RepetitionMetrics m = Good();
  m.hold_m = 0.2;
  EXPECT_NEAR(policy.Next(m, 2.0, 2.0).value, 1.5, 1e-12);
  EXPECT_NEAR(policy.Next(m, 0.6, 2.0).value, 0.5, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 1.5, 2.0).value, 1.8, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 1.9, 2.0).value, 2.0, 1e-12);
  EXPECT_EQ(policy.Next(m, 0.0, 0.0).value, 0.0);  // no hold prescribed: nothing to adapt
}

TEST(SpeedPolicy, SlowsAboveTheTrajectoryThresholdAndRestoresGradually) {
  SpeedPolicy policy({});  // threshold 0.08 m, -0.10, floor 50 %, +0.05
  RepetitionMetrics m = Good();
  m.trajectory_m = 0.15;
  EXPECT_NEAR(policy.Next(m, 1.0, 1.0).value, 0.9, 1e-12);
  EXPECT_NEAR(policy.Next(m, 0.55, 1.0).value, 0.5, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 0.8, 1.0).value, 0.85, 1e-12);
  EXPECT_EQ(policy.Next(Good(), 1.0, 1.0).value, 1.0);
}

TEST(WaitPolicy, FollowsThePerformanceWithinTheBounds) {
  WaitPolicy policy({});  // good >= 0.8, poor < 0.5, 0.5 s steps, [1, 10] s
  EXPECT_NEAR(WaitPolicy::Performance(Good()), 0.96, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 3.0, 3.0).value, 2.5, 1e-12);
  EXPECT_NEAR(policy.Next(Good(), 1.2, 3.0).value, 1.0, 1e-12);
  RepetitionMetrics poor = Good();
  poor.trajectory_score = 0.1;
  poor.hold_completion = 0.2;
  EXPECT_NEAR(policy.Next(poor, 3.0, 3.0).value, 3.5, 1e-12);
  EXPECT_NEAR(policy.Next(poor, 9.8, 3.0).value, 10.0, 1e-12);
  RepetitionMetrics middling = Good();
  middling.trajectory_score = 0.6;
  middling.hold_completion = 0.7;
  EXPECT_NEAR(policy.Next(middling, 2.0, 3.0).value, 2.5, 1e-12);  // back toward the prescription
  EXPECT_NEAR(policy.Next(middling, 3.0, 3.0).value, 3.0, 1e-12);
}

TEST(Adapter, CombinesThePoliciesAndLogsEveryChange) {
  Adapter adapter({0.9, 2.0, 3.0, 1.0, 5}, {});
  RepetitionMetrics m = Good();
  m.apex_m = 0.2;
  m.reached_amplitude = 0.8;
  m.hold_m = 0.2;
  m.trajectory_m = 0.15;
  m.trajectory_score = 0.4;
  m.hold_completion = 0.3;
  const AdaptationStep step = adapter.Adapt(m);
  EXPECT_NEAR(step.next.amplitude, 0.81, 1e-12);
  EXPECT_NEAR(step.next.hold_s, 1.5, 1e-12);
  EXPECT_NEAR(step.next.speed, 0.9, 1e-12);
  EXPECT_NEAR(step.next.wait_s, 3.5, 1e-12);
  EXPECT_EQ(step.next.repetitions, 5);
  ASSERT_EQ(step.changes.size(), 4u);
  ASSERT_EQ(step.log.size(), 4u);
  EXPECT_EQ(step.log[0].rfind("amplitude 0.9 -> 0.81: ", 0), 0u) << step.log[0];
  EXPECT_EQ(adapter.current().amplitude, step.next.amplitude);
  EXPECT_EQ(adapter.prescribed().amplitude, 0.9);
}

TEST(Adapter, KeepsEverythingAfterAnUntrackedRepetitionAndWhenDisabled) {
  Adapter adapter({0.9, 2.0, 3.0, 1.0, 5}, {});
  RepetitionMetrics lost;
  lost.valid = false;
  const AdaptationStep step = adapter.Adapt(lost);
  EXPECT_TRUE(step.changes.empty());
  EXPECT_EQ(step.log.size(), 1u);
  EXPECT_EQ(adapter.current().amplitude, 0.9);

  AdaptationSettings off;
  off.amplitude.enabled = off.hold.enabled = off.speed.enabled = off.wait.enabled = false;
  Adapter fixed({0.9, 2.0, 3.0, 1.0, 5}, off);
  RepetitionMetrics bad = Good();
  bad.apex_m = bad.hold_m = bad.trajectory_m = 0.5;
  EXPECT_TRUE(fixed.Adapt(bad).changes.empty());
}

}  // namespace
}  // namespace vt::motion
