// Every text the unit says, in each shipped language, spoken by espeak-ng into WAV files (its own
// synthesis to a buffer, hal/speech_synthesis.h, written and read back by hal/wav_file.h): each
// is speech, not silence, and a language's texts together last what their words and the rate
// predict, within 20 %.
//
// The expected duration: espeak-ng's rate is words per minute, so the words take
// words * 60 / rate seconds; to that come the pauses espeak-ng makes at the clause marks inside
// a text (its translate.h: 400 ms at '.' and '?', 450 ms at '!', 200 ms at ',', 300 ms at ':'
// and ';', at its default 175 words a minute; taken here to scale with the rate like the
// words). A mark that ends a text ends the utterance and adds nothing. A word is a run of
// letters or digits, so "87" counts as one (it is spoken as two or three). One text alone
// strays far from this (a single long word, "Ausgezeichnet!", takes twice its share), so the
// bound is on the sum of a language's texts, as a patient hears them over a session.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "config/exercise_library.h"
#include "config/message_catalogue.h"
#include "hal/speech_synthesis.h"
#include "hal/wav_file.h"
#include "test_paths.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

constexpr int kEspeakDefaultWpm = 175;
constexpr double kTolerance = 0.20;  // issue #21

// What the texts' placeholders are filled with, as in a session.
std::string Filled(const config::Messages& m, config::MessageId id) {
  return m.Format(id, {{"score", "87"},
                       {"count", "2"},
                       {"total", "5"},
                       {"done", "5"},
                       {"seconds", "3"},
                       {"program", "Schulter"},
                       {"exercise", "Schulter"}});
}

bool IsWordByte(unsigned char c) {
  return c >= 0x80 || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

// Words: runs of letters and digits (any non-ASCII byte is part of a letter; the catalogue's
// non-ASCII punctuation, typographic apostrophes and no-break spaces, joins or ends a word the
// same way in all four languages); "'" and '-' inside a run join it.
int CountWords(const std::string& text) {
  int words = 0;
  bool in_word = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool joiner = (c == '\'' || c == '-') && in_word && i + 1 < text.size() &&
                        IsWordByte(static_cast<unsigned char>(text[i + 1]));
    // U+00A0 and U+202F (no-break spaces, French) separate words.
    const bool no_break_space =
        (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0xa0) ||
        (c == 0xe2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
         static_cast<unsigned char>(text[i + 2]) == 0xaf);
    if (no_break_space) {
      in_word = false;
      i += c == 0xc2 ? 1 : 2;
      continue;
    }
    // "¡" (U+00A1) is punctuation.
    if (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0xa1) {
      in_word = false;
      ++i;
      continue;
    }
    if (IsWordByte(c) || joiner) {
      if (!in_word) ++words;
      in_word = true;
    } else {
      in_word = false;
    }
  }
  return words;
}

// espeak-ng's clause pauses inside `text`, seconds at its default rate.
double ClausePausesS(const std::string& text) {
  size_t end = text.size();
  while (end > 0 && text[end - 1] == ' ') --end;
  double pauses = 0;
  for (size_t i = 0; i + 1 < end; ++i) {
    // A mark ends a clause where a space follows it ("3.5" and "m." inside a word do not).
    const bool before_space = text[i + 1] == ' ';
    if (!before_space) continue;
    switch (text[i]) {
      case '.':
      case '?':
        pauses += 0.40;
        break;
      case '!':
        pauses += 0.45;
        break;
      case ',':
        pauses += 0.20;
        break;
      case ':':
      case ';':
        pauses += 0.30;
        break;
      default:
        break;
    }
  }
  return pauses;
}

double ExpectedS(const std::string& text, int rate_wpm) {
  return CountWords(text) * 60.0 / rate_wpm + ClausePausesS(text) * kEspeakDefaultWpm / rate_wpm;
}

// Samples louder than this (of 32767) count as speech, not silence or dither.
constexpr int kLoudSample = 1000;

TEST(SpokenCatalogue, TheModelCountsWordsAndPauses) {
  EXPECT_EQ(CountWords("Repetition 2 of 5: score 87."), 6);
  EXPECT_EQ(CountWords("Placez-vous face à l’écran"), 4);
  EXPECT_EQ(CountWords("Let's try again."), 3);
  EXPECT_EQ(CountWords("Bravo\u202f! Votre score est de 87."), 6);
  EXPECT_EQ(CountWords("¡Muy bien!"), 2);
  EXPECT_DOUBLE_EQ(ClausePausesS("Paused: press START, hold STOP."), 0.5);
  EXPECT_DOUBLE_EQ(ClausePausesS("Score\u00a0: 87"), 0.3);
}

TEST(SpokenCatalogue, EachLanguageSpeaksItsTextsAtTheRateItsWordsPredict) {
  const auto dir = test::TempDir("spoken_catalogue");
  const config::MessageCatalogue catalogue =
      config::LoadMessageCatalogue(test::ConfigDir() + "/messages", nullptr);
  std::vector<config::ExerciseEntry> exercises;
  for (const char* name :
       {"shoulder-abduction-right", "shoulder-extension-right", "shoulder-scaption-right"}) {
    std::vector<Error> errors;
    auto entry = config::LoadExerciseEntry(test::ConfigDir() + "/exercises", name, &errors);
    ASSERT_TRUE(entry.ok()) << entry.error().Message();
    exercises.push_back(*entry);
  }
  for (const int rate : {160, 240}) {  // the shipped configuration's rate, and a brisk one
    for (const std::string language : {"en", "de", "es", "fr"}) {
      SCOPED_TRACE(language + " at " + std::to_string(rate) + " wpm");
      const config::Messages& m = *catalogue.ForLanguage(language);
      ASSERT_EQ(m.language(), language);
      std::vector<std::string> texts;
      for (int i = 0; i < config::kMessageCount; ++i) {
        texts.push_back(Filled(m, static_cast<config::MessageId>(i)));
      }
      for (const config::ExerciseEntry& e : exercises) {
        texts.push_back(config::ExerciseTitle(e, language));
      }
      double spoken_s = 0, expected_s = 0;
      int words = 0;
      for (size_t i = 0; i < texts.size(); ++i) {
        SCOPED_TRACE(texts[i]);
        auto audio = hal::SynthesizeSpeech(texts[i], {language, rate, ""});
        ASSERT_TRUE(audio.ok()) << audio.error().Message();
        const std::string wav =
            (dir / (language + "_" + std::to_string(rate) + "_" + std::to_string(i) + ".wav"))
                .string();
        ASSERT_TRUE(hal::WriteWavFile(wav, *audio).ok());
        auto back = hal::ReadWavFile(wav);
        ASSERT_TRUE(back.ok()) << back.error().Message();
        size_t loud = 0;
        for (int16_t s : back->samples) loud += std::abs(static_cast<int>(s)) > kLoudSample;
        EXPECT_GT(loud, back->samples.size() / 10) << "speech, not silence";
        spoken_s += back->DurationS();
        expected_s += ExpectedS(texts[i], rate);
        words += CountWords(texts[i]);
      }
      std::printf("%s at %d wpm: %zu texts, %d words, %.1f s spoken, %.1f s expected (%+.0f %%)\n",
                  language.c_str(), rate, texts.size(), words, spoken_s, expected_s,
                  100 * (spoken_s / expected_s - 1));
      EXPECT_NEAR(spoken_s / expected_s, 1.0, kTolerance);
    }
  }
}

}  // namespace
}  // namespace vt::daemon
