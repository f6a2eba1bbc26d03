// [voice]: spoken guidance (issue #21): the instruction when an exercise begins, the countdown,
// each repetition's count and score, the reminder when a constraint is violated, the session's
// end, synthesised by espeak-ng (hal/speech_synthesis.h) on a thread of its own.
//
// Keys (every key optional):
//   enabled = false
//   language = "" (the voice speaks the texts' language: the program's, else [kiosk] language;
//     a code espeak-ng's voices list, "en-us", picks the variant for texts of its language, "en";
//     texts of another language keep their own voice. One no voice speaks is logged at start
//     and the unit stays silent)
//   voice = "" (any) | "female" | "male"
//   rate [80, 450] words a minute = 175, volume [0, 1] = 1
//   output = "alsa" (default) | "wav"; alsa only: alsa_device = "default"; wav only: wav_dir =
//     "speech" (a folder of utterance_NNNNN.wav with their texts, relative to the file)
// A missing audio device is one log line at start; the session goes on without speech.
#pragma once

#include <string>
#include <string_view>

namespace vt::config {

class TableReader;

enum class VoiceOutput { kAlsa, kWav };

struct VoiceConfig {
  bool enabled = false;
  std::string language;  // empty: the texts' language
  std::string voice;  // "", "female", "male"
  int rate_wpm = 175;
  double volume = 1.0;
  VoiceOutput output = VoiceOutput::kAlsa;
  std::string alsa_device = "default";
  std::string wav_dir;  // absolute; wav only

  bool operator==(const VoiceConfig&) const = default;
};

// The espeak-ng language to speak texts of `text_language` in: `voice.language` when it is a
// variant of that language ("en-us" for "en"), else `text_language`.
std::string SpeechLanguage(const VoiceConfig& voice, std::string_view text_language);

// Reads the [voice] table `t` into `out` (internal to config/; errors go to t's log).
void ReadVoiceTable(TableReader& t, VoiceConfig* out);

}  // namespace vt::config
