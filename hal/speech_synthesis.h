// Spoken guidance: one text synthesised into 16-bit mono PCM in memory by libespeak-ng (Debian's
// libespeak-ng1, voices from espeak-ng-data). No espeak header leaks out of this backend.
//
// espeak-ng keeps one global engine per process: every call here takes one process-wide lock,
// so calls from several threads are safe but run one at a time. The engine is started on the
// first call and kept for the life of the process.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "hal/pcm_audio.h"

namespace vt::hal {

// espeak-ng's documented speaking-rate range, words per minute, and its own default.
inline constexpr int kMinSpeechRateWpm = 80;
inline constexpr int kMaxSpeechRateWpm = 450;
inline constexpr int kDefaultSpeechRateWpm = 175;

struct SpeechOptions {
  // A language code as espeak-ng's voices list it: "en", "de", "es", "fr", or with a region,
  // "en-us". A bare code also takes its regional voices ("pt" finds "pt-br").
  std::string language = "en";
  int rate_wpm = kDefaultSpeechRateWpm;  // kMinSpeechRateWpm..kMaxSpeechRateWpm
  // "female", "male", or empty for the language's first voice of either.
  std::string voice;
};

// Checks the options without synthesising: a rate outside the range or a language no installed
// voice speaks is an error naming it (file empty). Starts the engine if needed; the engine's own
// failures, here and below, name "espeak-ng" as their file.
Status CheckSpeechOptions(const SpeechOptions& options);

// Speaks UTF-8 `text` into samples at espeak-ng's rate (22050 Hz for its voices). Errors: the
// options (as CheckSpeechOptions), empty text, or the engine failing to start or synthesise.
Result<PcmAudio> SynthesizeSpeech(std::string_view text, const SpeechOptions& options);

// Every language code the installed voices list, sorted, without repeats.
Result<std::vector<std::string>> SpeechLanguages();

}  // namespace vt::hal
