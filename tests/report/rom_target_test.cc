#include "daemon/report/rom_target.h"

#include <gtest/gtest.h>

#include "report_fixture.h"

namespace vt::daemon::report {
namespace {

TEST(ReportRomTargets, PeakElevationGrowsWithTheAmplitude) {
  RomTargets targets;
  auto full = targets.PeakElevationDeg(test::ShippedDemonstration(), 1.0);
  auto prescribed = targets.PeakElevationDeg(test::ShippedDemonstration(), 0.9);
  auto lowest = targets.PeakElevationDeg(test::ShippedDemonstration(), 0.75 * 0.9);
  ASSERT_TRUE(full) << full.error().Message();
  ASSERT_TRUE(prescribed && lowest);
  // A shoulder abduction raises the arm well above hanging, and less at a lower amplitude.
  EXPECT_GT(*full, 60);
  EXPECT_LE(*full, 180);
  EXPECT_LT(*prescribed, *full);
  EXPECT_LT(*lowest, *prescribed);
}

TEST(ReportRomTargets, SaysWhyWhenTheDemonstrationCannotBeRead) {
  RomTargets targets;
  auto missing = targets.PeakElevationDeg("/nonexistent/demonstration.csv", 0.9);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().Message().find("/nonexistent/demonstration.csv"), std::string::npos);
  EXPECT_FALSE(targets.PeakElevationDeg(test::ShippedDemonstration(), 0));
  EXPECT_FALSE(targets.PeakElevationDeg(test::ShippedDemonstration(), 1.5));
}

TEST(ReportAttachRomTargets, FillsTargetsOrTheReason) {
  ReportData data;
  SessionReport s;
  ExerciseReport known, unknown;
  known.record.demonstration = test::ShippedDemonstration();
  known.record.prescription.amplitude = 0.9;
  RepetitionReport rep;
  rep.record.parameters.amplitude = 0.8;
  known.repetitions.push_back(rep);
  unknown.record.demonstration = "/nonexistent/demonstration.csv";
  unknown.record.prescription.amplitude = 0.9;
  unknown.repetitions.push_back(rep);
  s.exercises = {known, unknown};
  data.sessions.push_back(s);
  RomTargets targets;
  AttachRomTargets(&data, &targets);
  const ExerciseReport& a = data.sessions[0].exercises[0];
  const ExerciseReport& b = data.sessions[0].exercises[1];
  ASSERT_TRUE(a.rom_target_deg);
  EXPECT_TRUE(a.rom_target_note.empty());
  ASSERT_TRUE(a.repetitions[0].played_rom_target_deg);
  EXPECT_LT(*a.repetitions[0].played_rom_target_deg, *a.rom_target_deg);
  EXPECT_FALSE(b.rom_target_deg);
  EXPECT_FALSE(b.repetitions[0].played_rom_target_deg);
  EXPECT_NE(b.rom_target_note.find("unavailable"), std::string::npos);
  EXPECT_NE(b.rom_target_note.find("/nonexistent/demonstration.csv"), std::string::npos);
}

}  // namespace
}  // namespace vt::daemon::report
