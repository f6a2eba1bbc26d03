// espeak-ng's synthesis into memory: every shipped guidance language speaks a short sentence of
// plausible length and loudness, the rate shortens it, and bad options are errors naming them.
// Bounds are wide on purpose: espeak-ng's exact sample counts vary between builds and voices.
#include "hal/speech_synthesis.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace vt::hal {
namespace {

// A five-word sentence per language, as the loop would say it.
struct Sentence {
  const char* language;
  const char* text;
};
constexpr Sentence kSentences[] = {
    {"en", "Raise your right arm slowly."},
    {"de", "Heben Sie langsam den Arm."},
    {"es", "Levante el brazo muy despacio."},
    {"fr", "Levez le bras très lentement."},
};

// Samples louder than this (of 32767) count as speech, not silence or dither.
constexpr int kLoudSample = 1000;

int LoudSamples(const PcmAudio& audio) {
  int loud = 0;
  for (int16_t s : audio.samples) loud += std::abs(static_cast<int>(s)) > kLoudSample;
  return loud;
}

TEST(SpeechSynthesis, EachLanguageSpeaksAShortSentence) {
  for (const Sentence& sentence : kSentences) {
    SCOPED_TRACE(sentence.language);
    auto audio = SynthesizeSpeech(sentence.text, {sentence.language, kDefaultSpeechRateWpm, ""});
    ASSERT_TRUE(audio.ok()) << audio.error().Message();
    EXPECT_GT(audio->sample_rate_hz, 8000);
    EXPECT_LE(audio->sample_rate_hz, 48000);
    const double seconds = audio->DurationS();
    std::printf("%s at %d wpm: %.2f s (%zu samples at %d Hz)\n", sentence.language,
                kDefaultSpeechRateWpm, seconds, audio->samples.size(), audio->sample_rate_hz);
    EXPECT_GT(seconds, 0.3);
    EXPECT_LT(seconds, 10.0);
    // At least a tenth of the samples are voiced: it is speech, not a silent buffer.
    EXPECT_GT(LoudSamples(*audio), static_cast<int>(audio->samples.size() / 10));
  }
}

TEST(SpeechSynthesis, FasterRateGivesShorterSpeech) {
  const char* text = "Lower your arm and rest for a moment.";
  auto slow = SynthesizeSpeech(text, {"en", 120, ""});
  auto fast = SynthesizeSpeech(text, {"en", 300, ""});
  ASSERT_TRUE(slow.ok()) << slow.error().Message();
  ASSERT_TRUE(fast.ok()) << fast.error().Message();
  const double ratio = fast->DurationS() / slow->DurationS();
  std::printf("120 wpm %.2f s, 300 wpm %.2f s, ratio %.2f\n", slow->DurationS(), fast->DurationS(),
              ratio);
  EXPECT_LT(ratio, 0.8);
  EXPECT_GT(ratio, 0.1);
}

TEST(SpeechSynthesis, UnknownLanguageIsAnErrorNamingIt) {
  auto audio = SynthesizeSpeech("Hello.", {"xx-nolang", kDefaultSpeechRateWpm, ""});
  ASSERT_FALSE(audio.ok());
  EXPECT_NE(audio.error().Message().find("xx-nolang"), std::string::npos)
      << audio.error().Message();
  const Status checked = CheckSpeechOptions({"", kDefaultSpeechRateWpm, ""});
  EXPECT_FALSE(checked.ok());
}

TEST(SpeechSynthesis, RateOutsideItsRangeIsAnError) {
  for (int rate : {kMinSpeechRateWpm - 1, kMaxSpeechRateWpm + 1, 0, -5}) {
    auto audio = SynthesizeSpeech("Hello.", {"en", rate, ""});
    ASSERT_FALSE(audio.ok()) << rate;
    EXPECT_NE(audio.error().reason.find(std::to_string(rate)), std::string::npos)
        << audio.error().reason;
  }
  EXPECT_TRUE(CheckSpeechOptions({"en", kMinSpeechRateWpm, ""}).ok());
  EXPECT_TRUE(CheckSpeechOptions({"en", kMaxSpeechRateWpm, ""}).ok());
}

TEST(SpeechSynthesis, EmptyTextIsAnError) {
  auto audio = SynthesizeSpeech("  ", {"en", kDefaultSpeechRateWpm, ""});
  ASSERT_FALSE(audio.ok());
  EXPECT_NE(audio.error().reason.find("empty"), std::string::npos);
}

TEST(SpeechSynthesis, ListsTheGuidanceLanguages) {
  auto languages = SpeechLanguages();
  ASSERT_TRUE(languages.ok()) << languages.error().Message();
  for (const char* code : {"en", "de", "es", "fr"}) {
    EXPECT_TRUE(CheckSpeechOptions({code, kDefaultSpeechRateWpm, ""}).ok()) << code;
  }
  EXPECT_GT(languages->size(), 4u);
}

// The engine is global: calls from several threads take turns and each gets its own speech.
TEST(SpeechSynthesis, CallsFromSeveralThreadsEachGetTheirOwnSpeech) {
  std::vector<Result<PcmAudio>> results(4, Error{});
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&results, i] {
      results[i] = SynthesizeSpeech(kSentences[i].text, {kSentences[i].language, 200, ""});
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(results[i].ok()) << results[i].error().Message();
    EXPECT_GT(results[i]->DurationS(), 0.3) << kSentences[i].language;
    EXPECT_LT(results[i]->DurationS(), 10.0) << kSentences[i].language;
  }
}

}  // namespace
}  // namespace vt::hal
