// The report's range-of-motion targets come from the store alone and are the loop's (issue #22):
// for an exercise the clinician corrected, the target the patient was measured against is the
// one of the corrected motion, and the report shows that one, not the raw demonstration's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "daemon/core/exercise_runner.h"
#include "daemon/core/session_recorder.h"
#include "daemon/report/store_reader.h"
#include "daemon/store/session_store.h"
#include "session_fixture.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

class StoredRomTargetTest : public SessionTest {
 protected:
  // The therapist's peak elevation at the prescribed amplitude for a correction of `percent`.
  double PrescribedTarget(double percent) {
    config::ProgramExercise exercise = config_.program.exercises[0];
    exercise.entry.correction_percent = percent;
    auto prepared = motion::PreparedExercise::Load(exercise.entry.demonstration, percent);
    EXPECT_TRUE(prepared) << prepared.error().Message();
    if (!prepared) return std::numeric_limits<double>::quiet_NaN();
    auto runner = ExerciseRunner::Create(exercise, *prepared, config_.loop.rate_hz);
    EXPECT_TRUE(runner) << runner.error().Message();
    return runner ? (*runner)->prescribed_target_rom_deg()
                  : std::numeric_limits<double>::quiet_NaN();
  }
};

TEST_F(StoredRomTargetTest, TheReportsTargetIsTheOneTheLoopUsedForACorrectedExercise) {
  const fs::path dir = fs::path(::testing::TempDir()) / "stored_rom_target";
  fs::remove_all(dir);
  const std::string db = (dir / "sessions.db").string();
  auto store = SessionStore::Open(db);
  ASSERT_TRUE(store) << store.error().Message();

  // The clinician's full correction of the shipped demonstration (§3.2).
  config_.program.exercises[0].entry.correction_percent = 100;
  UsePatient(config_.body_source.patient);
  {
    StoreRecorder store_recorder(&*store);
    recorder_.also = &store_recorder;
    Tick({Press(hal::Button::kStart)});
    RunUntil(SessionState::kDone);
    ASSERT_EQ(session_->state(), SessionState::kDone);
    recorder_.also = nullptr;
    ASSERT_EQ(store_recorder.FlushAtShutdown(), 0u);
  }
  ASSERT_EQ(recorder_.exercise_target_rom_deg.size(), 1u);
  const double loop_target = recorder_.exercise_target_rom_deg[0];
  ASSERT_FALSE(std::isnan(loop_target));
  EXPECT_DOUBLE_EQ(loop_target, PrescribedTarget(100));
  ASSERT_FALSE(recorder_.repetitions.empty());

  // The report, from the database alone.
  auto data = report::ReadStore(db, "");
  ASSERT_TRUE(data) << data.error().Message();
  ASSERT_EQ(data->sessions.size(), 1u);
  ASSERT_EQ(data->sessions[0].exercises.size(), 1u);
  const report::ExerciseReport& exercise = data->sessions[0].exercises[0];
  EXPECT_EQ(exercise.record.target_rom_deg, loop_target);
  EXPECT_TRUE(exercise.rom_target_note.empty());
  ASSERT_EQ(exercise.repetitions.size(), recorder_.repetitions.size());
  for (size_t i = 0; i < exercise.repetitions.size(); ++i) {
    const RepetitionOutcome& played = recorder_.repetitions[i];
    const RepetitionRecord& stored = exercise.repetitions[i].record;
    // What the patient's range of motion was measured against, bit for bit.
    EXPECT_EQ(stored.metrics.target_rom_deg, played.metrics.target_rom.elevation_deg) << i;
    EXPECT_EQ(stored.metrics.rom_elevation_deg, played.metrics.rom.elevation_deg) << i;
    EXPECT_EQ(stored.metrics.checks.size(), played.metrics.constraints.size()) << i;
    EXPECT_EQ(stored.adaptation.size(), played.adaptation.changes.size()) << i;
  }
}

TEST_F(StoredRomTargetTest, TheLoopsTargetIsSampledAtItsRateFromTheCorrectedMotion) {
  const double raw = PrescribedTarget(0);
  const double corrected = PrescribedTarget(100);
  ASSERT_FALSE(std::isnan(raw));
  ASSERT_FALSE(std::isnan(corrected));
  // A sane elevation either way: the shipped exercise is an abduction above 45 degrees.
  EXPECT_GT(raw, 45);
  EXPECT_GT(corrected, 45);
  EXPECT_LT(corrected, 180);
  // The correction moves the peak (1.8 degrees on the shipped exercise), so a report that took
  // the raw demonstration's would differ from what the patient was measured against.
  EXPECT_GT(std::abs(raw - corrected), 0.5);
  RecordProperty("raw_target_deg", std::to_string(raw));
  RecordProperty("corrected_target_deg", std::to_string(corrected));
}

}  // namespace
}  // namespace vt::daemon
