// Where spoken guidance goes (issue #21): the sound card through ALSA, or WAV files in a folder
// (a unit without speakers, tests, a clinician checking what is said). No ALSA header leaks out.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "base/result.h"
#include "hal/pcm_audio.h"

namespace vt::hal {

class SpeechOutput {
 public:
  virtual ~SpeechOutput() = default;
  // Plays `audio` (the speech of `text`) to the end, or until `interrupted()` turns true (it is
  // asked between short chunks: a newer utterance replaces this one). Fails naming the device
  // or the file.
  virtual Status Play(const PcmAudio& audio, std::string_view text,
                      const std::function<bool()>& interrupted) = 0;
  // "alsa default", "wav /var/lib/vtherapist/speech".
  virtual std::string Describe() const = 0;
};

// The ALSA PCM `device` ("default"), opened now so that a missing device is known at once.
Result<std::unique_ptr<SpeechOutput>> OpenAlsaSpeechOutput(const std::string& device);

// utterance_00000.wav, utterance_00001.wav, ... in `dir` (created), each beside a .txt of its
// text; an interrupted utterance is written whole (a file has no listener to interrupt).
Result<std::unique_ptr<SpeechOutput>> OpenWavSpeechOutput(const std::string& dir);

}  // namespace vt::hal
