#include "config/voice_config.h"

#include "config/language_code.h"
#include "config/toml_reader.h"

namespace vt::config {

std::string SpeechLanguage(const VoiceConfig& voice, std::string_view text_language) {
  if (!voice.language.empty() &&
      PrimaryLanguage(voice.language) == PrimaryLanguage(text_language)) {
    return voice.language;
  }
  return std::string(text_language);
}

void ReadVoiceTable(TableReader& t, VoiceConfig* out) {
  t.Bool("enabled", &out->enabled);
  ReadLanguageCode(t, "language", &out->language);
  t.Choice("voice",
           {{"", std::string()}, {"female", std::string("female")}, {"male", std::string("male")}},
           &out->voice);
  t.Integer("rate", 80, 450, &out->rate_wpm);
  t.Number("volume", Range::Closed(0, 1), &out->volume);
  if (t.Has("output") &&
      !t.Choice("output", {{"alsa", VoiceOutput::kAlsa}, {"wav", VoiceOutput::kWav}},
                &out->output)) {
    return;
  }
  t.RejectKeysOfOtherKinds("output", out->output == VoiceOutput::kWav ? "wav" : "alsa",
                           {{"alsa", {"alsa_device"}}, {"wav", {"wav_dir"}}});
  if (out->output == VoiceOutput::kAlsa) {
    t.String("alsa_device", &out->alsa_device, false, 128);
  } else {
    out->wav_dir = (t.document().dir / "speech").lexically_normal().string();
    t.Path("wav_dir", PathKind::kAny, &out->wav_dir);
  }
}

}  // namespace vt::config
