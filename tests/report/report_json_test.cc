#include "daemon/report/report_json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "report_fixture.h"

namespace vt::daemon::report {
namespace {

TEST(ReportJson, HoldsTheSummariesAndEveryRepetition) {
  ReportData data;
  data.db_path = "sessions.db";
  data.schema_version = 2;
  SessionReport s;
  s.session.id = 7;
  s.session.record = {"p1", "program", "2024-05-01T09:30:00+02:00", ClockKind::kVirtual, "cfg"};
  ExerciseReport exercise;
  exercise.record.name = "abduction";
  exercise.record.prescription = {0.9, 2, 3, 1, 4};
  exercise.rom_target_note = "target range of motion unavailable: x";
  for (int i = 0; i < 2; ++i) {
    RepetitionReport rep;
    rep.record = test::MakeRepetition(1, i, 0.9, i == 0 ? 70 : std::nan(""), i == 0);
    rep.record.metrics.checks = {
        {"ElbowRight", "point", "ShoulderRight", 0.09, 1.5, i == 0, "Keep it straight"}};
    exercise.repetitions.push_back(rep);
  }
  s.exercises.push_back(exercise);
  data.sessions.push_back(s);

  const nlohmann::json j = ReportJson(data);
  EXPECT_EQ(j["database"], "sessions.db");
  EXPECT_TRUE(j["patient"].is_null());
  EXPECT_EQ(j["summary"]["sessions"], 1);
  EXPECT_EQ(j["summary"]["repetitions_done"], 2);
  EXPECT_EQ(j["summary"]["repetitions_prescribed"], 4);
  EXPECT_DOUBLE_EQ(j["summary"]["mean_score"].get<double>(), 70);
  EXPECT_EQ(j["summary"]["weeks"][0]["week"], "2024-W18");
  EXPECT_DOUBLE_EQ(j["summary"]["sessions_per_week"].get<double>(), 1);
  const nlohmann::json& session = j["sessions"][0];
  EXPECT_EQ(session["status"], "in progress");
  EXPECT_TRUE(session["ended"].is_null());
  EXPECT_EQ(session["iso_week"], "2024-W18");
  const nlohmann::json& ex = session["exercises"][0];
  EXPECT_TRUE(ex["rom_target_deg"].is_null());
  EXPECT_EQ(ex["rom_target_note"], "target range of motion unavailable: x");
  EXPECT_EQ(ex["prescribed"]["repetitions"], 4);
  const nlohmann::json& reps = ex["repetitions"];
  ASSERT_EQ(reps.size(), 2u);
  EXPECT_TRUE(reps[1]["metrics"]["score"].is_null());  // NaN is null, not invalid JSON
  EXPECT_EQ(reps[0]["warnings"].size(), 1u);
  EXPECT_EQ(reps[1]["warnings"].size(), 0u);
  EXPECT_EQ(reps[1]["checks"].size(), 1u);
  EXPECT_EQ(reps[0]["adaptation"].size(), 2u);
  EXPECT_EQ(reps[0]["warnings"][0]["reminder"], "Keep it straight");
  EXPECT_TRUE(nlohmann::json::accept(j.dump()));
}

}  // namespace
}  // namespace vt::daemon::report
