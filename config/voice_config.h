// [voice]: spoken guidance (issue #21): the instruction when an exercise begins, the countdown,
// each repetition's count and score, the reminder when a constraint is violated, the session's
// end, synthesised by espeak-ng (hal/speech_synthesis.h) on a thread of its own.
//
// Keys (every key optional):
//   enabled = false
//   language = "en" (a language code espeak-ng's voices list: "en", "de", "es", "fr", "en-us";
//     one no voice speaks is logged at start and the unit stays silent)
//   voice = "" (any) | "female" | "male"
//   rate [80, 450] words a minute = 175, volume [0, 1] = 1
//   output = "alsa" (default) | "wav"; alsa only: alsa_device = "default"; wav only: wav_dir =
//     "speech" (a folder of utterance_NNNNN.wav with their texts, relative to the file)
// A missing audio device is one log line at start; the session goes on without speech.
#pragma once

#include <string>

namespace vt::config {

class TableReader;

enum class VoiceOutput { kAlsa, kWav };

struct VoiceConfig {
  bool enabled = false;
  std::string language = "en";
  std::string voice;  // "", "female", "male"
  int rate_wpm = 175;
  double volume = 1.0;
  VoiceOutput output = VoiceOutput::kAlsa;
  std::string alsa_device = "default";
  std::string wav_dir;  // absolute; wav only

  bool operator==(const VoiceConfig&) const = default;
};

// Reads the [voice] table `t` into `out` (internal to config/; errors go to t's log).
void ReadVoiceTable(TableReader& t, VoiceConfig* out);

}  // namespace vt::config
