// Recording an exercise on the unit, in the service on the virtual clock: a long START press
// while idle, the countdown, the capture of a real recording (IRDS) replayed as the body source
// with the demonstrator standing still before and after, and the new library entry; STOP
// cancels and saves nothing; the screen shows each step.
#include "daemon/core/record_mode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config/exercise_library.h"
#include "config/message_catalogue.h"
#include "daemon/core/screen_scene.h"
#include "daemon/core/service.h"
#include "daemon/store/session_store.h"
#include "motion/skeleton_stream_csv.h"
#include "service_fixture.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

namespace fs = std::filesystem;

// The IRDS abduction with `before_s` of rest before it and `after_s` after it, as a CSV in `dir`.
std::string StandMoveStand(const fs::path& dir, double before_s, double after_s) {
  auto stream = motion::ReadSkeletonStreamCsvFile(
      test::SharedData("irds_215_shoulder-abduction-left_05_correct.csv"));
  EXPECT_TRUE(stream.ok());
  const std::string path = (dir / "stand_move_stand.csv").string();
  EXPECT_TRUE(motion::WriteSkeletonStreamCsvFile(
                  path, test_fixture::WithRestAround(*stream, before_s, after_s))
                  .ok());
  return path;
}

struct RecordRun {
  std::vector<RecordMode::Phase> phases;  // each phase as it was entered
  std::vector<std::string> titles;        // each new title shown
  // The screen's title and line in German at each new title or line, and each English line.
  std::vector<std::string> german_titles;
  std::vector<std::string> german_details;
  std::vector<std::string> details;
  std::vector<std::string> english_titles;  // with each of `details`
  std::vector<std::string> saved;
  // The first frame of the capture kept after trimming the rest (of the first entry saved).
  int kept_first = -1;
  int sessions = -1;
};

RecordRun RunWithScript(const std::string& script) {
  const auto dir = test::TempDir("record_mode_" + std::to_string(getpid()) + "_" +
                                 std::to_string(std::hash<std::string>()(script) % 1000));
  fs::remove_all(dir / "recorded");
  test::WriteText(dir / "buttons.txt", script);
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[body_source]\nkind = \"replay\"\nfile = \"" + StandMoveStand(dir, 3.0, 2.0) +
          "\"\n[buttons]\nkind = \"scripted\"\nscript = \"buttons.txt\"\n"
          "[record]\nlibrary = \"recorded\"\ncountdown_s = 1\nresult_s = 2\n" +
          test_fixture::ShippedProgram(),
      0);
  Service service(options, nullptr);
  const config::MessageCatalogue catalogue =
      config::LoadMessageCatalogue(test::ConfigDir() + "/messages", nullptr);
  const std::shared_ptr<const config::Messages> german = catalogue.Find("de");
  EXPECT_NE(german, nullptr);
  RecordRun run;
  for (int tick = 0; tick < 30 * 12 && service.Step(); ++tick) {
    const RecordMode& record = service.record_mode();
    if (run.phases.empty() || run.phases.back() != record.phase()) run.phases.push_back(record.phase());
    if (record.active() && (run.titles.empty() || run.titles.back() != record.title())) {
      run.titles.push_back(record.title());
      // The screen while recording: the title, and the demonstrator's figure until the result.
      PatientView view;
      const render::Scene scene =
          BuildRecordScreen(record, *config::Messages::English(), view, 16.0 / 9.0);
      EXPECT_FALSE(scene.texts.empty());
      EXPECT_EQ(scene.texts.front().text, record.title());
    }
    if (record.active() && german != nullptr &&
        (run.details.empty() || run.details.back() != record.detail() ||
         run.english_titles.back() != record.title())) {
      run.details.push_back(record.detail());
      run.english_titles.push_back(record.title());
      PatientView view;
      const render::Scene scene = BuildRecordScreen(record, *german, view, 16.0 / 9.0);
      EXPECT_EQ(scene.texts.size(), 2u);
      if (scene.texts.size() == 2) {
        run.german_titles.push_back(scene.texts[0].text);
        run.german_details.push_back(scene.texts[1].text);
      }
    }
  }
  run.saved = service.record_mode().saved();
  for (const std::string& name : run.saved) {
    auto entry = config::LoadExerciseEntry((dir / "recorded").string(), name);
    EXPECT_TRUE(entry.ok()) << entry.error().Message();
    if (entry.ok()) {
      EXPECT_EQ(entry->arm, "right");
      std::ifstream file(entry->analysis);
      run.kept_first = nlohmann::json::parse(file)["trim"]["kept"][0];
    }
  }
  auto store = SessionStore::Open(options.db_path);
  if (store.ok()) {
    if (auto sessions = store->Sessions(); sessions.ok()) run.sessions = static_cast<int>(sessions->size());
  }
  return run;
}

using Phase = RecordMode::Phase;

TEST(RecordMode, ALongStartPressRecordsTheDemonstrationIntoTheLibrary) {
  const RecordRun run = RunWithScript("0.5 start long\n");
  EXPECT_EQ(run.phases, (std::vector<Phase>{Phase::kOff, Phase::kCountdown, Phase::kCapturing,
                                            Phase::kResult, Phase::kOff}));
  ASSERT_EQ(run.saved.size(), 1u);
  EXPECT_EQ(run.saved[0].rfind("recorded-", 0), 0u) << run.saved[0];
  ASSERT_FALSE(run.titles.empty());
  EXPECT_EQ(run.titles.front(), "Recording in 1");
  EXPECT_EQ(run.titles.back(), "Exercise saved");
  // The capture began 1.5 s before the arm moved: all but 0.3 s of that rest is trimmed.
  EXPECT_GE(run.kept_first, 30);
  EXPECT_LE(run.kept_first, 45);
  EXPECT_EQ(run.sessions, 0);  // recording is not a therapy session
}

TEST(RecordMode, StopCancelsAndSavesNothing) {
  const RecordRun run = RunWithScript("0.5 start long\n2.5 stop tap\n");
  EXPECT_TRUE(run.saved.empty());
  ASSERT_FALSE(run.titles.empty());
  EXPECT_EQ(run.titles.back(), "Not saved");
  ASSERT_FALSE(run.german_titles.empty());
  EXPECT_EQ(run.german_titles.back(), "Nicht gespeichert");
  EXPECT_EQ(run.german_details.back(), "Aufnahme abgebrochen");
}

// The screen's texts come from the message catalogue: every title and line of a recording, in
// German, from the countdown to the saved entry (record_mode.cc writes them in English).
TEST(RecordMode, AGermanRecordingScreenShowsEveryStepInGerman) {
  const RecordRun run = RunWithScript("0.5 start long\n");
  ASSERT_EQ(run.saved.size(), 1u);
  ASSERT_FALSE(run.german_titles.empty());
  EXPECT_EQ(run.german_titles.front(), "Aufnahme in 1");
  EXPECT_EQ(run.german_details.front(), "Stehen Sie still und zeigen Sie dann die Übung einmal");
  EXPECT_NE(std::find(run.german_titles.begin(), run.german_titles.end(), "Aufnahme läuft"),
            run.german_titles.end());
  EXPECT_NE(std::find(run.german_details.begin(), run.german_details.end(),
                      "0 s von 20: Drücken Sie START, wenn Sie fertig sind"),
            run.german_details.end());
  EXPECT_EQ(run.german_titles.back(), "Übung gespeichert");
  EXPECT_EQ(run.german_details.back().rfind(run.saved[0] + ": rechter Arm, ", 0), 0u)
      << run.german_details.back();
  // No English left on the screen: each German line differs from the English it came from.
  ASSERT_EQ(run.german_details.size(), run.details.size());
  for (size_t i = 0; i < run.details.size(); ++i) {
    EXPECT_NE(run.german_details[i], run.details[i]);
    EXPECT_NE(run.german_titles[i], run.english_titles[i]);
  }
}

TEST(RecordMode, AShortStartStillStartsASession) {
  const RecordRun run = RunWithScript("0.5 start tap\n");
  EXPECT_TRUE(run.saved.empty());
  EXPECT_EQ(run.phases, (std::vector<Phase>{Phase::kOff}));
  EXPECT_EQ(run.sessions, 1);
}

}  // namespace
}  // namespace vt::daemon
