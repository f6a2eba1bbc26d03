// Recording an exercise on the unit, in the service on the virtual clock: a long START press
// while idle, the countdown, the capture of a real recording (IRDS) replayed as the body source
// with the demonstrator standing still before and after, and the new library entry; STOP
// cancels and saves nothing; the screen shows each step, in its language. Then record mode
// alone, tick by tick: each line of its screen in German and in English.
#include "daemon/core/record_mode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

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

// `library`: where the entry is saved, under the test's folder.
RecordRun RunWithScript(const std::string& script, const std::string& library = "recorded") {
  const auto dir = test::TempDir("record_mode_" + std::to_string(getpid()) + "_" +
                                 std::to_string(std::hash<std::string>()(script + library) % 1000));
  fs::remove_all(dir / "recorded");
  test::WriteText(dir / "buttons.txt", script);
  const std::string record_section =
      "[record]\nlibrary = \"" + library + "\"\ncountdown_s = 1\nresult_s = 2\n";
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[body_source]\nkind = \"replay\"\nfile = \"" + StandMoveStand(dir, 3.0, 2.0) +
          "\"\n[buttons]\nkind = \"scripted\"\nscript = \"buttons.txt\"\n" + record_section +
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
// German, from the countdown to the saved entry (record mode hands over messages and values).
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

// A save the library refuses: the title in German, the library's own words as they are (no
// catalogue has them), the same on the English screen and in the journal.
TEST(RecordMode, ALibraryErrorIsShownAsItIsUnderAGermanTitle) {
  const RecordRun run = RunWithScript("0.5 start long\n", "buttons.txt");  // a file, no folder
  EXPECT_TRUE(run.saved.empty());
  ASSERT_FALSE(run.german_titles.empty());
  EXPECT_EQ(run.english_titles.back(), "Not saved");
  EXPECT_EQ(run.german_titles.back(), "Nicht gespeichert");
  EXPECT_NE(run.details.back().find("not a folder"), std::string::npos) << run.details.back();
  EXPECT_EQ(run.german_details.back(), run.details.back());
}

// Record mode alone on a virtual clock, its screen read back in German and in English.
class RecordScreen : public testing::Test {
 protected:
  static config::RecordConfig Config() {
    config::RecordConfig config;
    config.countdown_s = 3;
    config.seconds = 20;
    config.library = (test::TempDir("record_screen") / "library").string();
    return config;
  }

  void SetUp() override {
    auto german = config::LoadMessagesFile(test::ConfigDir() + "/messages/de.toml");
    ASSERT_TRUE(german.ok()) << german.error().Message();
    german_ = *german;
  }

  void Tick(double now_s, hal::SourceStatus status, std::vector<hal::ButtonEvent> buttons = {}) {
    record_.Tick(now_s, buttons, status, hal::BodyFrame{}, {"head", "neck"});
  }

  // The screen's title and line in `messages`' language.
  std::pair<std::string, std::string> Shown(const config::Messages& messages) const {
    const render::Scene scene = BuildRecordScreen(record_, messages, PatientView{}, 16.0 / 9.0);
    EXPECT_EQ(scene.texts.size(), 2u);
    if (scene.texts.size() < 2) return {};
    return {scene.texts[0].text, scene.texts[1].text};
  }
  std::pair<std::string, std::string> German() const { return Shown(*german_); }
  std::pair<std::string, std::string> English() const {
    return Shown(*config::Messages::English());
  }

  using Lines = std::pair<std::string, std::string>;
  RecordMode record_{Config(), ClockKind::kVirtual};
  std::shared_ptr<const config::Messages> german_;
};

// Every step of a recording in German; the English, and the journal, as record mode wrote them
// before the catalogue named them.
TEST_F(RecordScreen, EveryStepIsInGermanAndTheEnglishIsUnchanged) {
  record_.Begin(0.0);
  Tick(0.2, hal::SourceStatus::kNoNewFrame);
  EXPECT_EQ(German(),
            (Lines{"Aufnahme in 3", "Stehen Sie still und zeigen Sie dann die Übung einmal"}));
  EXPECT_EQ(English(), (Lines{"Recording in 3", "Stand still, then show the exercise once"}));
  Tick(3.0, hal::SourceStatus::kNoNewFrame);  // the capture begins
  EXPECT_EQ(record_.phase(), RecordMode::Phase::kCapturing);
  Tick(4.5, hal::SourceStatus::kNoNewFrame);
  EXPECT_EQ(German(),
            (Lines{"Aufnahme läuft", "1 s von 20: Drücken Sie START, wenn Sie fertig sind"}));
  EXPECT_EQ(English(), (Lines{"Recording", "1 s of 20: press START when done"}));
  Tick(10.9, hal::SourceStatus::kDisconnected);
  EXPECT_EQ(German(),
            (Lines{"Aufnahme läuft",
                   "7 s von 20: Drücken Sie START, wenn Sie fertig sind (Sensor getrennt)"}));
  EXPECT_EQ(English(),
            (Lines{"Recording", "7 s of 20: press START when done (sensor disconnected)"}));
  testing::internal::CaptureStderr();
  Tick(11.0, hal::SourceStatus::kNoNewFrame, {hal::ButtonEvent{hal::Button::kStart}});
  const std::string journal = testing::internal::GetCapturedStderr();
  EXPECT_EQ(record_.phase(), RecordMode::Phase::kResult);
  EXPECT_EQ(German(), (Lines{"Nicht gespeichert", "Während der Aufnahme war niemand zu sehen"}));
  EXPECT_EQ(English(), (Lines{"Not saved", "Nobody was seen during the recording"}));
  EXPECT_EQ(record_.title() + ": " + record_.detail(),
            "Not saved: Nobody was seen during the recording");
  EXPECT_EQ(journal, "vtherapistd: record: Not saved: Nobody was seen during the recording\n");
}

TEST_F(RecordScreen, StopInTheCountdownSaysCancelledInGerman) {
  record_.Begin(0.0);
  Tick(0.5, hal::SourceStatus::kNoNewFrame);
  testing::internal::CaptureStderr();
  Tick(1.0, hal::SourceStatus::kNoNewFrame, {hal::ButtonEvent{hal::Button::kStop}});
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "vtherapistd: record: Not saved: Recording cancelled\n");
  EXPECT_EQ(German(), (Lines{"Nicht gespeichert", "Aufnahme abgebrochen"}));
  EXPECT_EQ(English(), (Lines{"Not saved", "Recording cancelled"}));
}

// The saved entry's line names its arm in the language, both arms too; an arm the catalogue has
// no words for stays in English words, as before.
TEST(RecordSavedText, NamesTheArmInTheLanguage) {
  auto german = config::LoadMessagesFile(test::ConfigDir() + "/messages/de.toml");
  ASSERT_TRUE(german.ok()) << german.error().Message();
  const auto english = config::Messages::English();
  const std::string name = "recorded-20261225-093000";
  EXPECT_EQ((*german)->Format(RecordSavedText(name, "both", 1)), name + ": beide Arme, 1 Regel(n)");
  EXPECT_EQ(english->Format(RecordSavedText(name, "both", 1)),
            name + ": both arms, 1 constraint(s)");
  EXPECT_EQ((*german)->Format(RecordSavedText(name, "right", 2)),
            name + ": rechter Arm, 2 Regel(n)");
  EXPECT_EQ(english->Format(RecordSavedText(name, "right", 2)),
            name + ": right arm, 2 constraint(s)");
  EXPECT_EQ((*german)->Format(RecordSavedText(name, "left", 0)), name + ": linker Arm, 0 Regel(n)");
  EXPECT_EQ(english->Format(RecordSavedText(name, "left", 0)),
            name + ": left arm, 0 constraint(s)");
  EXPECT_EQ((*german)->Format(RecordSavedText(name, "none", 0)),
            name + ": none arm, 0 constraint(s)");
}

}  // namespace
}  // namespace vt::daemon
