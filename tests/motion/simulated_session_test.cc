// The adaptation loop of paper §5 against simulated patients, on the shipped real demonstration:
// what each profile must make the policies do (issue #4, "Must show").
#include "motion/simulated_session.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "shipped_exercise.h"

namespace vt::motion {
namespace {

using test::ShippedAbduction;

constexpr Prescription kPrescribed{0.9, 2.0, 3.0, 1.0, 6};

std::vector<SimulatedRepetition> Simulate(const PatientProfile& profile,
                                     SimulationOptions options = {}) {
  if (options.prescription.repetitions == 1 && options.prescription.hold_s == 0) {
    options.prescription = kPrescribed;
  }
  const Exercise& e = ShippedAbduction();
  auto reps = SimulateAdaptation(e.skeleton(), e.clip, e.analysis, profile, options);
  EXPECT_TRUE(reps.ok()) << (reps.ok() ? "" : reps.error().Message());
  if (!reps.ok()) return {};
  for (const SimulatedRepetition& r : *reps) {
    std::printf("  %-11s rep %d: a=%.3f h=%.2f w=%.2f s=%.2f traj %.3f apex %.3f hold %.3f "
                "score %.0f\n",
                profile.name.c_str(), r.metrics.repetition + 1, r.parameters.amplitude,
                r.parameters.hold_s, r.parameters.wait_s, r.parameters.speed,
                r.metrics.trajectory_m, r.metrics.apex_m, r.metrics.hold_m, r.metrics.score);
  }
  return std::move(*reps);
}

PatientProfile Named(const std::string& name) {
  PatientProfile p;
  p.name = name;
  return p;
}

TEST(SimulatedSession, HealthyKeepsThePrescriptionAndShortensTheWait) {
  const auto reps = Simulate(Named("healthy"));
  ASSERT_EQ(reps.size(), 6u);
  for (const SimulatedRepetition& r : reps) {
    EXPECT_EQ(r.parameters.amplitude, kPrescribed.amplitude);
    EXPECT_EQ(r.parameters.hold_s, kPrescribed.hold_s);
    EXPECT_EQ(r.parameters.speed, kPrescribed.speed);
    EXPECT_TRUE(r.metrics.valid);
    EXPECT_GE(r.metrics.score, 85) << r.metrics.score_text;
    EXPECT_EQ(r.metrics.violations, 0);
  }
  EXPECT_LT(reps.back().parameters.wait_s, kPrescribed.wait_s);
}

TEST(SimulatedSession, LimitedRangeBringsTheAmplitudeIntoComplianceAndBackWhenLifted) {
  PatientProfile limited = Named("limited-rom");
  limited.reachable_fraction = 0.7;
  const AdaptationSettings defaults;
  const auto reps = Simulate(limited);
  ASSERT_EQ(reps.size(), 6u);
  EXPECT_GT(reps[0].metrics.apex_m, defaults.amplitude.compliance_m);
  // Within 3 repetitions the apex is within the therapist's amplitude compliance...
  bool compliant = false;
  for (int r = 0; r < 3; ++r) {
    compliant = compliant || reps[r].metrics.apex_m <= defaults.amplitude.compliance_m;
  }
  EXPECT_TRUE(compliant);
  // ...and the target never drops below 75 % of the prescription.
  for (size_t r = 1; r < reps.size(); ++r) {
    EXPECT_GE(reps[r].parameters.amplitude, 0.75 * kPrescribed.amplitude - 1e-12);
    EXPECT_LT(reps[r].parameters.amplitude, kPrescribed.amplitude);
  }

  // The limit lifted after the third repetition: back to the prescription.
  SimulationOptions options;
  options.prescription = kPrescribed;
  options.prescription.repetitions = 10;
  options.before_repetition = [](int r, SimulatedPatient& patient) {
    if (r != 3) return;
    PatientProfile healed = patient.profile();
    healed.reachable_fraction = 1.0;
    ASSERT_TRUE(patient.SetProfile(healed).ok());
  };
  const auto lifted = Simulate(limited, options);
  ASSERT_EQ(lifted.size(), 10u);
  EXPECT_LT(lifted[3].parameters.amplitude, kPrescribed.amplitude);
  EXPECT_EQ(lifted.back().parameters.amplitude, kPrescribed.amplitude);
}

TEST(SimulatedSession, FatigueShortensTheHold) {
  PatientProfile tired = Named("fatigue");
  tired.hold_endurance_s = 2.5;
  tired.fatigue_s_per_rep = 0.6;
  const auto reps = Simulate(tired);
  ASSERT_EQ(reps.size(), 6u);
  EXPECT_EQ(reps[0].parameters.hold_s, kPrescribed.hold_s);
  EXPECT_LT(reps.back().parameters.hold_s, kPrescribed.hold_s);
  EXPECT_GT(reps.back().parameters.hold_s, 0);
}

TEST(SimulatedSession, ASlowPatientSlowsTheSpeed) {
  PatientProfile slow = Named("slow");
  slow.speed_fraction = 0.5;
  slow.lag_s = 0.3;
  const auto reps = Simulate(slow);
  ASSERT_EQ(reps.size(), 6u);
  double slowest = kPrescribed.speed;
  for (const SimulatedRepetition& r : reps) slowest = std::min(slowest, r.parameters.speed);
  EXPECT_LE(slowest, 0.8);
  EXPECT_LT(reps.back().parameters.speed, kPrescribed.speed);
}

TEST(SimulatedSession, ABentElbowIsReportedAsAnElbowViolation) {
  PatientProfile bent = Named("bent-elbow");
  bent.constraint_error = SimulatedConstraintError::kBentElbow;
  bent.elbow_bend_deg = 40;
  const auto reps = Simulate(bent);
  ASSERT_FALSE(reps.empty());
  for (const SimulatedRepetition& r : reps) {
    bool elbow = false;
    for (const ConstraintResult& c : r.metrics.constraints) {
      elbow = elbow || (c.violated && c.joint == "ElbowRight");
    }
    EXPECT_TRUE(elbow);
    EXPECT_NE(r.metrics.score_text.find("Keep your elbow straight"), std::string::npos);
  }
}

TEST(SimulatedSession, AMirroringPatientComparedInMirrorModeDoesAsWellAsHealthy) {
  PatientProfile mirroring = Named("mirror");
  mirroring.mirrors = true;
  SimulationOptions options;
  options.prescription = kPrescribed;
  options.compliance.mirror = true;
  const auto reps = Simulate(mirroring, options);
  ASSERT_FALSE(reps.empty());
  for (const SimulatedRepetition& r : reps) EXPECT_GE(r.metrics.score, 85);
  // Without mirror mode the same patient is seen not to move the therapist's arm.
  options.compliance.mirror = false;
  const auto unmirrored = Simulate(mirroring, options);
  EXPECT_LT(unmirrored.front().metrics.score, 50);
}

TEST(SimulatedSession, TheSameProfileAndSeedGiveTheSameSession) {
  PatientProfile tremor = Named("tremor");
  tremor.tremor_m = 0.02;
  const auto a = Simulate(tremor);
  const auto b = Simulate(tremor);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].metrics.trajectory_m, b[i].metrics.trajectory_m);
    EXPECT_EQ(a[i].parameters.wait_s, b[i].parameters.wait_s);
  }
  for (const SimulatedRepetition& r : a) EXPECT_GE(r.metrics.score, 80);
}

TEST(SimulatedSession, RefusesABadTickRateAndABadProfile) {
  const Exercise& e = ShippedAbduction();
  SimulationOptions options;
  options.tick_hz = 0;
  EXPECT_FALSE(SimulateAdaptation(e.skeleton(), e.clip, e.analysis, {}, options).ok());
  PatientProfile bad;
  bad.reachable_fraction = 0;
  EXPECT_FALSE(SimulateAdaptation(e.skeleton(), e.clip, e.analysis, bad, {}).ok());
}

}  // namespace
}  // namespace vt::motion
