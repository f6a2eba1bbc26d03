// Spoken guidance off the caller's thread: a text is synthesised and written as a WAV beside its
// text; texts said while one is being spoken replace each other, so the newest is the one heard;
// the ALSA output without a sound card is a clear error naming the device.
#include "hal/speech_player.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hal/wav_file.h"
#include "test_support.h"

namespace vt::hal {
namespace {

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SpeechPlayer, WritesEachTextAsAWavBesideItsText) {
  const auto dir = test::TempDir("speech_player_wav");
  auto output = OpenWavSpeechOutput((dir / "speech").string());
  ASSERT_TRUE(output) << output.error().Message();
  SpeechPlayer player(std::move(*output), {}, 0.5);
  player.Say("Raise your right arm out to the side");
  player.Drain();
  EXPECT_EQ(player.spoken(), 1);
  EXPECT_FALSE(player.TakeFailure().has_value());
  auto audio = ReadWavFile((dir / "speech/utterance_00000.wav").string());
  ASSERT_TRUE(audio) << audio.error().Message();
  EXPECT_GT(audio->DurationS(), 1.0);
  int peak = 0;
  for (const int16_t s : audio->samples) peak = std::max(peak, std::abs(int{s}));
  EXPECT_GT(peak, 1000) << "not silent";
  EXPECT_LT(peak, 32767 / 2 + 1) << "volume 0.5 halves the samples";
  EXPECT_EQ(ReadText(dir / "speech/utterance_00000.txt"), "Raise your right arm out to the side\n");
}

TEST(SpeechPlayer, TheNewestTextReplacesOnesNotYetSpoken) {
  const auto dir = test::TempDir("speech_player_newest");
  auto output = OpenWavSpeechOutput((dir / "speech").string());
  ASSERT_TRUE(output) << output.error().Message();
  SpeechPlayer player(std::move(*output), {}, 1.0);
  for (const char* text : {"Three", "Two", "One", "Go"}) player.Say(text);
  player.Drain();
  EXPECT_EQ(player.spoken() + player.replaced(), 4);
  EXPECT_GE(player.replaced(), 1) << "four texts said at once cannot all be spoken";
  // Whatever was written last is the newest text.
  std::string last;
  for (int i = 0; i < 4; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "speech/utterance_%05d.txt", i);
    if (std::filesystem::exists(dir / name)) last = ReadText(dir / name);
  }
  EXPECT_EQ(last, "Go\n");
}

TEST(SpeechPlayer, AnAudioDeviceThatIsNotThereIsAnErrorNamingIt) {
  auto output = OpenAlsaSpeechOutput("hw:97,0");
  ASSERT_FALSE(output);
  EXPECT_NE(output.error().Message().find("alsa hw:97,0"), std::string::npos)
      << output.error().Message();
}

}  // namespace
}  // namespace vt::hal
