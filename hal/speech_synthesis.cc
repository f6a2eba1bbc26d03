// espeak-ng into memory (speech_synthesis.h): one global engine behind one lock.
#include "hal/speech_synthesis.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <mutex>
#include <optional>

namespace vt::hal {
namespace {

// espeak-ng's engine, its voice and its callback are process-global: one lock for all of it.
std::mutex& EngineMutex() {
  static std::mutex mutex;
  return mutex;
}

// Where the synth callback appends; set only while EngineMutex() is held for a synthesis.
std::vector<int16_t>* g_collecting = nullptr;

int CollectSamples(short* wav, int count, espeak_EVENT* /*events*/) {
  // A null `wav` marks the end; a count of 0 is not the end (speak_lib.h).
  if (wav != nullptr && count > 0 && g_collecting != nullptr) {
    g_collecting->insert(g_collecting->end(), wav, wav + count);
  }
  return 0;  // 0: go on
}

// Starts the engine once (under the lock): its sample rate, or why it cannot start.
Result<int> StartEngineLocked() {
  static std::optional<Result<int>> started;
  if (started) return *started;
  // DONT_EXIT: without its data espeak-ng would otherwise exit() the whole process.
  const int rate =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
  const espeak_VOICE** voices = rate > 0 ? espeak_ListVoices(nullptr) : nullptr;
  if (rate <= 0) {
    started = Result<int>(Error{"espeak-ng", 0, "cannot start the speech engine"});
  } else if (voices == nullptr || voices[0] == nullptr) {
    started =
        Result<int>(Error{"espeak-ng", 0, "no voices installed (is espeak-ng-data installed?)"});
  } else {
    espeak_SetSynthCallback(CollectSamples);
    started = Result<int>(rate);
  }
  return *started;
}

// The languages of every voice, listed once after the engine started (the voices are files
// read by espeak_ListVoices; they do not change under a running process). Each voice's
// `languages` is a list of (priority byte, name, NUL) ended by an empty name (speak_lib.h).
const std::vector<std::string>& ListLanguagesLocked() {
  static const std::vector<std::string> languages = [] {
    std::vector<std::string> out;
    const espeak_VOICE** voices = espeak_ListVoices(nullptr);
    for (int v = 0; voices != nullptr && voices[v] != nullptr; ++v) {
      const char* entry = voices[v]->languages;
      while (entry != nullptr && entry[0] != '\0') {
        const char* name = entry + 1;  // skip the priority byte
        out.emplace_back(name);
        entry = name + std::strlen(name) + 1;
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }();
  return languages;
}

bool EqualNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// `code` names a listed language itself or is the bare code of a regional one ("en" of
// "en-us").
bool IsListedLanguage(const std::vector<std::string>& listed, std::string_view code) {
  return std::any_of(listed.begin(), listed.end(), [code](const std::string& name) {
    return EqualNoCase(name, code) ||
           (name.size() > code.size() && name[code.size()] == '-' &&
            EqualNoCase(std::string_view(name).substr(0, code.size()), code));
  });
}

Status CheckOptionsLocked(const SpeechOptions& options) {
  if (options.rate_wpm < kMinSpeechRateWpm || options.rate_wpm > kMaxSpeechRateWpm) {
    return Error{"", 0,
                 "speech rate " + std::to_string(options.rate_wpm) +
                     " words per minute is outside " + std::to_string(kMinSpeechRateWpm) + ".." +
                     std::to_string(kMaxSpeechRateWpm)};
  }
  auto engine = StartEngineLocked();
  if (!engine.ok()) return engine.error();
  if (options.language.empty() || !IsListedLanguage(ListLanguagesLocked(), options.language)) {
    return Error{"", 0,
                 "unknown language \"" + options.language + "\": no espeak-ng voice speaks it"};
  }
  return {};
}

}  // namespace

Status CheckSpeechOptions(const SpeechOptions& options) {
  std::lock_guard lock(EngineMutex());
  return CheckOptionsLocked(options);
}

Result<PcmAudio> SynthesizeSpeech(std::string_view text, const SpeechOptions& options) {
  std::lock_guard lock(EngineMutex());
  if (Status checked = CheckOptionsLocked(options); !checked.ok()) return checked.error();
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return Error{"", 0, "nothing to say: the text is empty"};
  }
  espeak_VOICE spec{};
  const std::string language(options.language);
  spec.languages = language.c_str();
  spec.gender = options.voice == "male" ? 1 : options.voice == "female" ? 2 : 0;
  if (espeak_SetVoiceByProperties(&spec) != EE_OK) {
    return Error{"espeak-ng", 0, "cannot select a voice for \"" + language + "\""};
  }
  if (espeak_SetParameter(espeakRATE, options.rate_wpm, 0) != EE_OK) {
    return Error{"espeak-ng", 0, "cannot set the speech rate"};
  }
  PcmAudio audio;
  audio.sample_rate_hz = *StartEngineLocked();
  const std::string nul_terminated(text);
  g_collecting = &audio.samples;
  // Synchronous output: espeak_Synth returns once every sample went through the callback.
  const espeak_ERROR spoken = espeak_Synth(nul_terminated.c_str(), nul_terminated.size() + 1, 0,
                                           POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
  g_collecting = nullptr;
  if (spoken != EE_OK) {
    return Error{"espeak-ng", 0, "synthesis failed (error " + std::to_string(spoken) + ")"};
  }
  return audio;
}

Result<std::vector<std::string>> SpeechLanguages() {
  std::lock_guard lock(EngineMutex());
  auto engine = StartEngineLocked();
  if (!engine.ok()) return engine.error();
  return ListLanguagesLocked();
}

}  // namespace vt::hal
