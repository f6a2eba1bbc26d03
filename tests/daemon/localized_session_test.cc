// The session, its screen and its voice in the patient's language (issue #21): a program in
// German, Spanish or French shows and says the catalogue's texts and the exercise's own title in
// that language; a language without a catalogue shows English.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "config/message_catalogue.h"
#include "config/patient_profile_file.h"
#include "daemon/core/screen_scene.h"
#include "daemon/core/spoken_guidance.h"
#include "session_fixture.h"
#include "test_paths.h"

namespace vt::daemon {
namespace {

using config::MessageId;

class LocalizedSessionTest : public SessionTest {
 protected:
  // A new session whose program is in `language`, with the shipped catalogue.
  void UseLanguage(const std::string& language) {
    config_.program.language = language;
    UsePatient(config_.body_source.patient);
    std::vector<Error> errors;
    catalogue_ = std::make_shared<const config::MessageCatalogue>(
        config::LoadMessageCatalogue(vt::test::ConfigDir() + "/messages", &errors));
    ASSERT_TRUE(errors.empty()) << errors.front().Message();
    session_->SetCatalogue(catalogue_);
  }
  std::vector<std::string> Texts() const {
    std::vector<std::string> out;
    for (const auto& t :
         BuildScreenScene(*session_, {}, render::FigureLayout::kSideBySide, 16.0 / 9).texts) {
      out.push_back(t.text);
    }
    return out;
  }
  bool Shows(const std::string& text) const {
    const std::vector<std::string> texts = Texts();
    return std::find(texts.begin(), texts.end(), text) != texts.end();
  }
  // Ticks until `state`, collecting what the guidance says.
  void RunSaying(SessionState state, std::vector<std::string>* said) {
    for (double end = now_ + 200; now_ < end && session_->state() != state;) {
      Tick();
      for (std::string& s : guidance_.Update(*session_)) said->push_back(std::move(s));
    }
  }
  const config::Messages& Language(const std::string& code) const {
    return *catalogue_->ForLanguage(code);
  }

  std::shared_ptr<const config::MessageCatalogue> catalogue_;
  SpokenGuidance guidance_;
};

TEST_F(LocalizedSessionTest, AGermanProgramShowsAndSaysGerman) {
  UseLanguage("de");
  Run(0.5);
  EXPECT_EQ(session_->messages().language(), "de");
  EXPECT_TRUE(Shows("Drücken Sie START"));
  EXPECT_EQ(session_->message(), "Drücken Sie START, um zu beginnen: Shoulder abduction");
  Tick({Press(hal::Button::kStart)});
  EXPECT_EQ(session_->message(), "Machen Sie sich bereit: 3");
  std::vector<std::string> said;
  for (std::string& s : guidance_.Update(*session_)) said.push_back(std::move(s));
  RunSaying(SessionState::kExercise, &said);
  const std::string title = "Heben Sie den rechten Arm seitlich an";
  ASSERT_GE(said.size(), 4u);
  EXPECT_EQ(said[0], title);
  EXPECT_EQ(said[1], "3");
  EXPECT_TRUE(Shows(title));
  EXPECT_TRUE(Shows("Wiederholung 1 von 5"));
  EXPECT_EQ(session_->message(), title + ": Wiederholung 1 von 5");
  said.clear();
  while (session_->runner() != nullptr && session_->runner()->completed() < 1) {
    Tick();
    for (std::string& s : guidance_.Update(*session_)) said.push_back(std::move(s));
  }
  ASSERT_FALSE(said.empty());
  const std::string score = config::WholeNumber(session_->last_score());
  EXPECT_EQ(said.back().rfind("Wiederholung 1 von 5: " + score + " Punkte.", 0), 0u) << said.back();
  EXPECT_TRUE(Shows("Punkte: " + score));
  // The score's text is German too, and it is what the voice adds.
  const std::string& why = session_->last_score_text();
  EXPECT_TRUE(why.rfind("Ausgezeichnet!", 0) == 0 || why.rfind("Gut.", 0) == 0) << why;
  EXPECT_NE(said.back().find(why), std::string::npos);
  RunUntil(SessionState::kDone);
  EXPECT_TRUE(Shows("Gut gemacht!"));
  EXPECT_EQ(session_->message().rfind("Gut gemacht! 5 von 5 Wiederholungen", 0), 0u)
      << session_->message();
  // The stored results stay in English for the clinician.
  ASSERT_FALSE(recorder_.repetitions.empty());
  EXPECT_EQ(recorder_.repetitions[0].metrics.score_text.rfind("Excellent!", 0), 0u);
}

TEST_F(LocalizedSessionTest, SpanishAndFrenchProgramsShowTheirOwnWords) {
  for (const auto& [language, start, title] :
       {std::tuple{"es", "Pulse START", "Levante el brazo derecho hacia el lado"},
        std::tuple{"fr", "Appuyez sur START", "Levez le bras droit sur le côté"}}) {
    SCOPED_TRACE(language);
    UseLanguage(language);
    Run(0.2);
    EXPECT_TRUE(Shows(start));
    Tick({Press(hal::Button::kStart)});
    RunUntil(SessionState::kExercise);
    EXPECT_TRUE(Shows(title));
    EXPECT_TRUE(Shows(
        Language(language).Format(MessageId::kRepetitionCount, {{"count", "1"}, {"total", "5"}})));
  }
}

TEST_F(LocalizedSessionTest, AReminderIsShownAndSaidInTheProgramsLanguage) {
  auto profile = config::LoadPatientProfile(vt::test::ConfigDir() + "/patients/bent-elbow.toml");
  ASSERT_TRUE(profile.ok()) << profile.error().Message();
  config_.program.language = "fr";
  UsePatient(*profile);
  catalogue_ = std::make_shared<const config::MessageCatalogue>(
      config::LoadMessageCatalogue(vt::test::ConfigDir() + "/messages", nullptr));
  session_->SetCatalogue(catalogue_);
  Tick({Press(hal::Button::kStart)});
  std::vector<std::string> said;
  RunSaying(SessionState::kExercise, &said);
  int shown = 0;
  for (int i = 0; i < 30 * 8; ++i) {
    Tick();
    for (std::string& s : guidance_.Update(*session_)) said.push_back(std::move(s));
    shown += Shows("Gardez le coude tendu") ? 1 : 0;
  }
  EXPECT_GT(shown, 30);
  EXPECT_NE(std::find(said.begin(), said.end(), "Gardez le coude tendu"), said.end());
}

TEST_F(LocalizedSessionTest, ALanguageWithoutACatalogueShowsEnglish) {
  UseLanguage("it");
  Run(0.2);
  EXPECT_EQ(session_->messages().language(), "en");
  EXPECT_TRUE(Shows("Press START"));
  // The unit's language applies when the program has none.
  config_.program.language.clear();
  config_.kiosk.language = "es";
  ASSERT_TRUE(session_->Reconfigure(config_));
  EXPECT_EQ(session_->messages().language(), "es");
}

// The store's line (StoreRecorder::ScreenNotice hands over its message and values) is said in
// the screen's language, its reason and its count with it; a verbatim text stays as it is.
TEST_F(LocalizedSessionTest, TheStoreNoticeIsShownInTheProgramsLanguage) {
  const auto notice = [&](const config::MessageText& text) {
    const render::Scene scene =
        BuildScreenScene(*session_, {}, render::FigureLayout::kSideBySide, 16.0 / 9, text);
    return scene.texts.back().text;  // the notice comes last
  };
  const auto not_saved = [](MessageId reason) {
    return config::MessageText{MessageId::kStoreNotSaved, {{"reason", reason}}};
  };
  UseLanguage("de");
  Run(0.5);
  EXPECT_EQ(notice(not_saved(MessageId::kStoreDiskFull)),
            "Ergebnisse noch nicht gespeichert: Speicher voll");
  EXPECT_EQ(notice({MessageId::kStoreAllSaved}), "Alle Ergebnisse gespeichert");
  EXPECT_EQ(notice({MessageId::kOutboxWaiting, {{"count", "230"}}}),
            "230 Ergebnisse warten auf das Senden an die Praxis");
  EXPECT_EQ(notice({MessageId::kOutboxFull}),
            "Ausgang voll: Neue Ergebnisse bleiben auf diesem Gerät");
  EXPECT_EQ(notice(config::MessageText::Verbatim("Something else")), "Something else");
  UseLanguage("fr");
  Run(0.5);
  EXPECT_EQ(notice(not_saved(MessageId::kStoreBusy)),
            "Résultats pas encore enregistrés\u00a0: base de données occupée");
  UseLanguage("es");
  Run(0.5);
  EXPECT_EQ(notice(not_saved(MessageId::kStoreReadOnly)),
            "Resultados aún no guardados: almacenamiento de solo lectura");
  // English, byte for byte as before the catalogue named these.
  UseLanguage("en");
  Run(0.5);
  EXPECT_EQ(notice(not_saved(MessageId::kStoreCannotOpen)),
            "Results not saved yet: database cannot be opened");
  EXPECT_EQ(notice({MessageId::kOutboxWaiting, {{"count", "230"}}}),
            "230 results waiting to be sent to the clinic");
}

}  // namespace
}  // namespace vt::daemon
