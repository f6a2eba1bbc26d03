// The kiosk's message catalogue (config/message_catalogue.h): the shipped languages are complete
// and well formed, a bad file is refused with its file and line and its language falls back to
// English, placeholders are filled, and the language keys of the unit and the program.
#include "config/message_catalogue.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "config/daemon_config.h"
#include "config/exercise_library.h"
#include "config/program_file.h"
#include "config_files.h"
#include "motion/compliance.h"
#include "motion/repetition_score.h"
#include "test_paths.h"

namespace vt::config {
namespace {

using test::ConfigTestDir;
using test::WriteFile;

const std::vector<std::string> kShipped = {"de", "en", "es", "fr"};

std::string MessagesDir() { return test::ConfigDir() + "/messages"; }

// A complete German file with `key`'s line replaced by `line` (or dropped when empty).
std::string GermanWith(const std::string& key, const std::string& line) {
  auto german = LoadMessagesFile(MessagesDir() + "/de.toml");
  EXPECT_TRUE(german.ok());
  std::string text;
  for (int i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    if (MessageKey(id) == key) {
      if (!line.empty()) text += line + "\n";
      continue;
    }
    text += std::string(MessageKey(id)) + " = \"" + std::string((*german)->Text(id)) + "\"\n";
  }
  return text;
}

TEST(MessageCatalogue, ShipsEnglishGermanSpanishAndFrenchComplete) {
  std::vector<Error> errors;
  const MessageCatalogue catalogue = LoadMessageCatalogue(MessagesDir(), &errors);
  for (const Error& error : errors) ADD_FAILURE() << error.Message();
  EXPECT_EQ(catalogue.languages(), kShipped);
  for (const std::string& language : kShipped) {
    const auto messages = catalogue.Find(language);
    ASSERT_NE(messages, nullptr) << language;
    EXPECT_EQ(messages->language(), language);
    int translated = 0;
    for (int i = 0; i < kMessageCount; ++i) {
      const auto id = static_cast<MessageId>(i);
      EXPECT_FALSE(messages->Text(id).empty()) << language << " " << MessageKey(id);
      translated += messages->Text(id) != EnglishMessage(id) ? 1 : 0;
    }
    // A translation, not a copy of English ("START" and "Bien." may stay the same).
    if (language != "en") {
      EXPECT_GE(translated, kMessageCount - 3) << language;
    }
  }
}

TEST(MessageCatalogue, BuiltInEnglishHasAKeyAndWellFormedPlaceholdersForEveryMessage) {
  std::set<std::string_view> keys;
  for (int i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    EXPECT_TRUE(keys.insert(MessageKey(id)).second) << "two messages named " << MessageKey(id);
    EXPECT_EQ(MessageIdOfKey(MessageKey(id)), id);
    EXPECT_FALSE(EnglishMessage(id).empty()) << MessageKey(id);
    EXPECT_TRUE(MessagePlaceholders(EnglishMessage(id)).ok()) << MessageKey(id);
  }
  for (motion::FeedbackPhrase phrase : motion::kFeedbackPhrases) {
    ASSERT_TRUE(MessageOf(phrase).has_value());
    EXPECT_EQ(EnglishMessage(*MessageOf(phrase)), motion::EnglishFeedback(phrase));
  }
}

TEST(MessageCatalogue, FormatFillsNamedPlaceholdersInAnyOrder) {
  const auto english = Messages::English();
  EXPECT_EQ(english->Format(MessageId::kRepetitionCount, {{"total", "5"}, {"count", "2"}}),
            "Repetition 2 of 5");
  auto german = LoadMessagesFile(MessagesDir() + "/de.toml");
  ASSERT_TRUE(german.ok()) << german.error().Message();
  EXPECT_EQ((*german)->Format(MessageId::kRepetitionCount, {{"count", "2"}, {"total", "5"}}),
            "Wiederholung 2 von 5");
  EXPECT_EQ(english->Format(MessageId::kScore, {}), "Score {score}") << "unfilled stays visible";
  EXPECT_EQ(WholeNumber(86.6), "87");
}

// A text another part hands over with its values (config/message_text.h: the recording screen,
// the store's line) is said in the language that formats it, the English unchanged.
TEST(MessageCatalogue, AMessageTextIsSaidInTheLanguageThatFormatsIt) {
  auto german = LoadMessagesFile(MessagesDir() + "/de.toml");
  ASSERT_TRUE(german.ok()) << german.error().Message();
  const auto english = Messages::English();
  const MessageText countdown{MessageId::kRecordCountdownTitle, {{"seconds", "3"}}};
  EXPECT_EQ((*german)->Format(countdown), "Aufnahme in 3");
  EXPECT_EQ(english->Format(countdown), "Recording in 3");
  const MessageText progress{MessageId::kRecordingProgress, {{"elapsed", "4"}, {"limit", "20"}}};
  EXPECT_EQ((*german)->Format(progress), "4 s von 20: Drücken Sie START, wenn Sie fertig sind");
  EXPECT_EQ(english->Format(progress), "4 s of 20: press START when done");
  const MessageText no_sensor{MessageId::kRecordingProgressNoSensor,
                              {{"elapsed", "4"}, {"limit", "20"}}};
  EXPECT_EQ((*german)->Format(no_sensor),
            "4 s von 20: Drücken Sie START, wenn Sie fertig sind (Sensor getrennt)");
  EXPECT_EQ(english->Format(no_sensor), "4 s of 20: press START when done (sensor disconnected)");
  // What record mode shows for a two-arm exercise (daemon/core/record_mode.cc).
  const MessageText both{MessageId::kRecordSavedBothArms, {{"name", "lift"}, {"count", "1"}}};
  EXPECT_EQ((*german)->Format(both), "lift: beide Arme, 1 Regel(n)");
  EXPECT_EQ(english->Format(both), "lift: both arms, 1 constraint(s)");
}

// A value that is a message is said in the same language as the text around it.
TEST(MessageCatalogue, AMessageValueIsSaidInTheSameLanguage) {
  auto german = LoadMessagesFile(MessagesDir() + "/de.toml");
  ASSERT_TRUE(german.ok()) << german.error().Message();
  const MessageText not_saved{MessageId::kStoreNotSaved, {{"reason", MessageId::kStoreDiskFull}}};
  EXPECT_EQ((*german)->Format(not_saved), "Ergebnisse noch nicht gespeichert: Speicher voll");
  EXPECT_EQ(Messages::English()->Format(not_saved), "Results not saved yet: disk full");
  EXPECT_EQ((*german)->Format(MessageId::kStoreNotSaved, {{"reason", MessageId::kStoreBusy}}),
            "Ergebnisse noch nicht gespeichert: Datenbank belegt");
}

// A text no catalogue has (a library's error) is the same in every language; an empty one is
// nothing.
TEST(MessageCatalogue, AVerbatimTextIsShownAsItIs) {
  auto german = LoadMessagesFile(MessagesDir() + "/de.toml");
  ASSERT_TRUE(german.ok()) << german.error().Message();
  const MessageText error = MessageText::Verbatim("cannot write /var/lib/x: No space");
  EXPECT_FALSE(error.empty());
  EXPECT_EQ((*german)->Format(error), "cannot write /var/lib/x: No space");
  EXPECT_EQ(Messages::English()->Format(error), "cannot write /var/lib/x: No space");
  const MessageText none;
  EXPECT_TRUE(none.empty());
  EXPECT_EQ((*german)->Format(none), "");
  EXPECT_FALSE(MessageText{MessageId::kStoreAllSaved}.empty());
}

TEST(MessageCatalogue, EnglishScoreTextIsTheOneTheResultsStore) {
  using motion::FeedbackPhrase;
  const auto english = Messages::English();
  for (double score : {95.0, 75.0, 55.0, 10.0}) {
    motion::RepetitionMetrics m;
    m.valid = true;
    m.trajectory_m = 0.2 * (1 - score / 100);
    m.apex_m = m.trajectory_m;
    m.hold_completion = score / 100;
    motion::ConstraintResult elbow;
    elbow.violated = score < 60;
    elbow.reminder = "Keep your elbow straight";
    elbow.reminder_phrase = FeedbackPhrase::kKeepElbowStraight;
    m.constraints.push_back(elbow);
    m.violations = elbow.violated ? 1 : 0;
    motion::ScoreRepetition(motion::ComplianceSettings{}, &m);
    EXPECT_EQ(english->ScoreText(m.score_band, m.score_advice), m.score_text) << score;
  }
  motion::RepetitionMetrics unseen;
  motion::ScoreRepetition(motion::ComplianceSettings{}, &unseen);
  EXPECT_EQ(english->ScoreText(unseen.score_band, unseen.score_advice), unseen.score_text);
}

TEST(MessageCatalogue, AMissingKeyRefusesTheFileAndItsLanguageShowsEnglish) {
  const auto dir = ConfigTestDir();
  const std::string file = WriteFile(dir, "de.toml", GermanWith("countdown_line", ""));
  std::vector<Error> errors;
  const MessageCatalogue catalogue = LoadMessageCatalogue(dir.string(), &errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].file, file);
  EXPECT_EQ(errors[0].reason, "countdown_line: required key missing");
  EXPECT_EQ(catalogue.Find("de"), nullptr);
  EXPECT_EQ(catalogue.ForLanguage("de")->language(), "en");
  EXPECT_EQ(catalogue.ForLanguage("de")->Text(MessageId::kCountdownLine), "Get ready: {seconds}");
}

TEST(MessageCatalogue, OtherPlaceholdersThanEnglishsAreRefusedAtTheirLine) {
  const auto dir = ConfigTestDir();
  // GermanWith writes one key a line in MessageId order.
  const std::string file = WriteFile(
      dir, "de.toml", GermanWith("countdown_line", "countdown_line = \"Bereit: {sekunden}\""));
  std::vector<Error> errors;
  auto loaded = LoadMessagesFile(file, &errors);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().file, file);
  EXPECT_EQ(loaded.error().line, static_cast<int>(MessageId::kCountdownLine) + 1);
  EXPECT_EQ(loaded.error().reason,
            "countdown_line: has placeholders {sekunden}, English has {seconds}");
  const std::string none = WriteFile(dir, "fr.toml", GermanWith("score", "score = \"Score\""));
  ASSERT_FALSE(LoadMessagesFile(none).ok());
  EXPECT_EQ(LoadMessagesFile(none).error().reason,
            "score: has placeholders none, English has {score}");
}

TEST(MessageCatalogue, StrayBracesUnknownKeysBadNamesAndSyntaxAreRefused) {
  const auto dir = ConfigTestDir();
  auto reason_of = [&](const std::string& name, const std::string& text) {
    auto loaded = LoadMessagesFile(WriteFile(dir, name, text));
    return loaded.ok() ? std::string("loaded") : loaded.error().Message();
  };
  EXPECT_NE(reason_of("de.toml", GermanWith("score", "score = \"Punkte {score\""))
                .find("score: a '{' that opens no placeholder like {count}"),
            std::string::npos);
  EXPECT_NE(reason_of("es.toml", GermanWith("score", "score = \"Punkte {score} }\""))
                .find("score: a '}' that closes no placeholder"),
            std::string::npos);
  EXPECT_NE(reason_of("it.toml", GermanWith("", "") + "goodbye = \"Ciao\"\n")
                .find(":" + std::to_string(kMessageCount + 1) + ": goodbye: unknown key"),
            std::string::npos);
  EXPECT_NE(reason_of("German.toml", "").find("not a language code"), std::string::npos);
  EXPECT_NE(reason_of("nl.toml", "score = \"Score {score}\"\nscore = 1\n").find("nl.toml:2:"),
            std::string::npos);
  EXPECT_NE(reason_of("pt.toml", GermanWith("score", "score = 87")).find("expected a string"),
            std::string::npos);
}

TEST(MessageCatalogue, AMissingFolderIsOneErrorAndEnglishRemains) {
  std::vector<Error> errors;
  const MessageCatalogue catalogue = LoadMessageCatalogue("/nonexistent/messages", &errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].Message().find("/nonexistent/messages"), std::string::npos);
  EXPECT_EQ(catalogue.languages(), std::vector<std::string>{"en"});
}

TEST(MessageCatalogue, AnEnglishFileRewordsTheBuiltInEnglish) {
  const auto dir = ConfigTestDir();
  std::string text;
  for (int i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    std::string english(EnglishMessage(id));
    if (id == MessageId::kPressStartTitle) english = "Push START";
    text += std::string(MessageKey(id)) + " = \"" + english + "\"\n";
  }
  WriteFile(dir, "en.toml", text);
  const MessageCatalogue catalogue = LoadMessageCatalogue(dir.string(), nullptr);
  EXPECT_EQ(catalogue.ForLanguage("en")->Text(MessageId::kPressStartTitle), "Push START");
}

TEST(MessageCatalogue, ARegionalCodeTakesItsLanguage) {
  const MessageCatalogue catalogue = LoadMessageCatalogue(MessagesDir(), nullptr);
  EXPECT_EQ(catalogue.ForLanguage("de-ch")->language(), "de");
  EXPECT_EQ(catalogue.ForLanguage("it")->language(), "en");
}

TEST(MessageCatalogue, EveryShippedExerciseHasATitleInEveryShippedLanguage) {
  const std::string library = test::ConfigDir() + "/exercises";
  int entries = 0;
  for (const auto& folder : std::filesystem::directory_iterator(library)) {
    std::vector<Error> errors;
    auto entry = LoadExerciseEntry(library, folder.path().filename().string(), &errors);
    ASSERT_TRUE(entry.ok()) << entry.error().Message();
    ++entries;
    for (const std::string& language : kShipped) {
      if (language == "en") continue;
      EXPECT_TRUE(entry->titles.contains(language)) << entry->name << " " << language;
      EXPECT_NE(ExerciseTitle(*entry, language), entry->title) << entry->name << " " << language;
    }
    EXPECT_EQ(ExerciseTitle(*entry, "en"), entry->title);
    EXPECT_EQ(ExerciseTitle(*entry, "it"), entry->title);
  }
  EXPECT_EQ(entries, 3);
}

TEST(LanguageKeys, TheProgramsLanguageReplacesTheUnits) {
  const auto dir = ConfigTestDir();
  test::WriteExercise(dir, "raise");
  WriteFile(dir, "program.toml", "language = \"de\"\n[[exercise]]\nexercise = \"raise\"\n");
  const std::string path = test::WriteConfig(
      dir,
      "[kiosk]\nlanguage = \"fr\"\nmessages = \"texts\"\n[program]\nfile = \"program.toml\"\n");
  auto config = LoadDaemonConfig(path);
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->kiosk.language, "fr");
  EXPECT_EQ(config->kiosk.messages_dir, (dir / "texts").string());
  EXPECT_EQ(config->program.language, "de");
  EXPECT_EQ(TextLanguage(*config), "de");
  config->program.language.clear();
  EXPECT_EQ(TextLanguage(*config), "fr");

  auto defaults = LoadDaemonConfig(test::WriteConfig(dir, test::kMinimalConfig));
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(TextLanguage(*defaults), "en");
  EXPECT_EQ(defaults->kiosk.messages_dir, (dir / "messages").string());
}

TEST(LanguageKeys, ABadLanguageCodeIsRefusedWithItsLine) {
  const auto dir = ConfigTestDir();
  const std::string path = test::WriteConfig(
      dir, std::string("[kiosk]\nlanguage = \"German\"\n") + test::kMinimalConfig);
  EXPECT_TRUE(test::FailsWith(LoadDaemonConfig(path), path, 2,
                              "kiosk.language: \"German\" is not a language code like \"en\" or "
                              "\"en-us\""));
}

TEST(LanguageKeys, TheVoiceFollowsTheTextsUnlessItNamesAVariantOfTheirLanguage) {
  VoiceConfig voice;
  EXPECT_EQ(SpeechLanguage(voice, "de"), "de");
  voice.language = "en-us";
  EXPECT_EQ(SpeechLanguage(voice, "en"), "en-us");
  EXPECT_EQ(SpeechLanguage(voice, "fr"), "fr");
}

}  // namespace
}  // namespace vt::config
