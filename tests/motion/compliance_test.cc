#include "motion/compliance.h"

#include <gtest/gtest.h>

#include "motion/body_points.h"
#include "motion/constraint_check.h"
#include "shipped_exercise.h"

namespace vt::motion {
namespace {

using test::ShippedAbduction;

const ExerciseTarget& Target() {
  static const ExerciseTarget target = [] {
    const Exercise& e = ShippedAbduction();
    auto t = ExerciseTarget::Build(e.skeleton(), e.clip, e.analysis);
    if (!t) ADD_FAILURE() << t.error().Message();
    return *t;
  }();
  return target;
}

PlaybackPhase PhaseOfFrame(int f) {
  const ApexDetection& apex = Target().apex();
  return f < apex.apex1 ? PlaybackPhase::kInit
         : f < apex.apex2 ? PlaybackPhase::kHold
                          : PlaybackPhase::kReturn;
}

// Plays the demonstration against a patient whose arm is `patient(frame)`.
template <typename PatientArm>
RepetitionMetrics Play(ComplianceTracker& tracker, PatientArm patient) {
  const auto& frames = Target().frames();
  const ApexDetection& apex = Target().apex();
  tracker.BeginRepetition(0, frames[apex.apex1], 1.0, (apex.apex2 - apex.apex1) / Target().fps());
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    tracker.Observe(f / Target().fps(), PhaseOfFrame(f), frames[f], patient(f));
  }
  return tracker.FinishRepetition();
}

TEST(ExerciseTarget, FindsTheRightArmAndTheConstraintsOfTheShippedAbduction) {
  EXPECT_EQ(Target().side(), Side::kRight);
  EXPECT_GT(Target().arm_length_m(), 0.4);
  EXPECT_LT(Target().arm_length_m(), 0.7);
  bool elbow = false;
  for (const ConstraintCheck& c : Target().constraints()) {
    if (c.kind == ConstraintCheckKind::kElbowAngle) {
      elbow = true;
      EXPECT_EQ(ConstraintReminder(c), "Keep your elbow straight");
    }
  }
  EXPECT_TRUE(elbow);
  // The init path runs from 0 at rest to 1 at the apex.
  const auto& frames = Target().frames();
  EXPECT_NEAR(Target().InitPathFraction(frames.front().wrist), 0.0, 0.02);
  EXPECT_NEAR(Target().InitPathFraction(frames[Target().apex().apex1].wrist), 1.0, 0.02);
}

TEST(ComplianceTracker, APatientWhoMovesExactlyLikeTheTherapistScoresFullMarks) {
  ComplianceTracker tracker(Target(), {});
  const auto& frames = Target().frames();
  const RepetitionMetrics m = Play(tracker, [&](int f) { return std::optional(frames[f]); });
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.trajectory_m, 0, 1e-12);
  EXPECT_NEAR(m.apex_m, 0, 1e-12);
  EXPECT_LT(m.hold_m, 0.03);  // the demonstrator's own small drift in the hold
  EXPECT_EQ(m.hold_completion, 1.0);
  EXPECT_EQ(m.violations, 0);
  EXPECT_NEAR(m.reached_amplitude, 1.0, 0.02);
  EXPECT_NEAR(m.rom.elevation_deg, m.target_rom.elevation_deg, 1e-9);
  EXPECT_GE(m.score, 99);
  EXPECT_EQ(m.score_text, "Excellent! You followed the movement closely.");
}

TEST(ComplianceTracker, APatientWhoStaysAtRestMissesTheApexAndTheHold) {
  ComplianceTracker tracker(Target(), {});
  const ArmPose rest = Target().frames().front();
  const RepetitionMetrics m = Play(tracker, [&](int) { return std::optional(rest); });
  EXPECT_TRUE(m.valid);
  EXPECT_GT(m.apex_m, 0.5);
  EXPECT_EQ(m.hold_completion, 0.0);
  EXPECT_LT(m.reached_amplitude, 0.05);
  EXPECT_LT(m.score, 30);
  EXPECT_LT(m.rom.elevation_deg, 30);
}

TEST(ComplianceTracker, AnUntrackedRepetitionIsInvalidAndSaysSo) {
  ComplianceTracker tracker(Target(), {});
  const RepetitionMetrics m = Play(tracker, [](int) { return std::optional<ArmPose>(); });
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.tracked_fraction, 0.0);
  EXPECT_EQ(m.score, 0);
  EXPECT_EQ(m.score_text, "You were not seen: step into view");
}

// The therapist's arm with the elbow bent by `degrees` toward the front.
ArmPose BendElbow(ArmPose arm, double degrees) {
  const Eigen::Vector3d forearm = arm.wrist - arm.elbow;
  Eigen::Vector3d axis = (arm.elbow).cross(Eigen::Vector3d::UnitZ());
  if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitX();
  arm.wrist = arm.elbow + Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()) * forearm;
  return arm;
}

TEST(ComplianceTracker, ABentElbowIsAViolationOnlyWhenItLastsTheMinimumDuration) {
  ComplianceSettings settings;
  settings.constraint_min_duration_s = 0.5;
  const auto& frames = Target().frames();
  const int fps = static_cast<int>(Target().fps());

  ComplianceTracker brief(Target(), settings);
  const RepetitionMetrics blip = Play(brief, [&](int f) {
    return std::optional(f >= 20 && f < 20 + fps / 5 ? BendElbow(frames[f], 45) : frames[f]);
  });
  for (const ConstraintResult& c : blip.constraints) EXPECT_FALSE(c.violated) << c.joint;

  ComplianceTracker bent(Target(), settings);
  uint32_t reminders = 0;
  const ApexDetection& apex = Target().apex();
  bent.BeginRepetition(0, frames[apex.apex1], 1.0, 1.0);
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    reminders |= bent.Observe(f / Target().fps(), PhaseOfFrame(f), frames[f],
                              BendElbow(frames[f], 45))
                     .reminders;
  }
  const RepetitionMetrics m = bent.FinishRepetition();
  ASSERT_EQ(m.violations, 1);
  int elbow = -1;
  for (int i = 0; i < static_cast<int>(m.constraints.size()); ++i) {
    if (m.constraints[i].violated) elbow = i;
  }
  ASSERT_GE(elbow, 0);
  EXPECT_EQ(m.constraints[elbow].joint, "ElbowRight");
  EXPECT_EQ(m.constraints[elbow].reference, "ShoulderRight");
  // A 45° bend moves the wrist through a chord of 2 L sin(22.5°).
  EXPECT_GT(m.constraints[elbow].max_deviation_m, 0.15);
  EXPECT_NE(reminders & (1u << elbow), 0u);
  EXPECT_EQ(bent.reminder(elbow), "Keep your elbow straight");
  EXPECT_NE(m.score_text.find("Keep your elbow straight"), std::string::npos) << m.score_text;
}

TEST(ComplianceTracker, ArrowsPointFromThePatientsWristToTheTherapistsInTheSensorFrame) {
  ComplianceTracker tracker(Target(), {});
  const ArmPose therapist = Target().frames()[Target().apex().apex1];
  ArmPose low = Target().frames().front();
  tracker.BeginRepetition(0, therapist, 1.0, 1.0);
  const TickFeedback& feedback = tracker.Observe(0, PlaybackPhase::kHold, therapist, low);
  ASSERT_TRUE(feedback.tracked);
  ASSERT_TRUE(feedback.has_arrow);
  EXPECT_EQ(feedback.arrow.joint, "WristRight");
  const Eigen::Vector3d expected =
      low.body.axes * (therapist.wrist - low.wrist).normalized();
  EXPECT_NEAR((feedback.arrow.direction - expected).norm(), 0, 1e-12);
  EXPECT_GT(feedback.arrow.direction.y(), 0.5);  // up: the hand is below the hold point
  EXPECT_NEAR(feedback.arrow.magnitude_m, feedback.distance_m, 1e-12);
  // Where the patient is the therapist, no arrow.
  EXPECT_FALSE(tracker.Observe(0.1, PlaybackPhase::kHold, therapist, therapist).has_arrow);
}

TEST(ComplianceTracker, MirrorModeComparesTheOppositeArmAsAMirrorImage) {
  ComplianceSettings settings;
  settings.mirror = true;
  ComplianceTracker tracker(Target(), settings);
  EXPECT_EQ(tracker.patient_side(), Side::kLeft);
  // A patient facing the therapist who raises the left arm as the therapist raises the right.
  BodyPoints points;
  // Facing the sensor, the person's left is the sensor's right (-x); the arm is out sideways.
  points.set(BodyPoint::kShoulderLeft, {-0.2, 1.4, 2.0});
  points.set(BodyPoint::kShoulderRight, {0.2, 1.4, 2.0});
  points.set(BodyPoint::kSpineBase, {0, 0.9, 2.0});
  points.set(BodyPoint::kElbowLeft, {-0.5, 1.4, 2.0});
  points.set(BodyPoint::kWristLeft, {-0.8, 1.4, 2.0});
  const auto arm = tracker.ObservePatient(0, points);
  ASSERT_TRUE(arm);
  EXPECT_EQ(arm->side, Side::kRight);  // described as the therapist's arm
  EXPECT_NEAR(MeasureShoulder(*arm).elevation_deg, 90, 1e-6);
}

}  // namespace
}  // namespace vt::motion
