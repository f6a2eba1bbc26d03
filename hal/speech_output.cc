#include "hal/speech_output.h"

#include <alsa/asoundlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "hal/wav_file.h"

namespace vt::hal {
namespace {

// A tenth of a second a chunk: how soon a newer utterance cuts in.
constexpr double kChunkS = 0.1;

class AlsaSpeechOutput final : public SpeechOutput {
 public:
  AlsaSpeechOutput(snd_pcm_t* pcm, std::string device) : pcm_(pcm), device_(std::move(device)) {}
  ~AlsaSpeechOutput() override { snd_pcm_close(pcm_); }

  Status Play(const PcmAudio& audio, std::string_view,
              const std::function<bool()>& interrupted) override {
    if (audio.sample_rate_hz <= 0 || audio.samples.empty()) return {};
    if (audio.sample_rate_hz != rate_) {
      // Mono 16-bit at the voice's rate, ALSA resampling if the card needs it; 0.2 s latency.
      const int set = snd_pcm_set_params(pcm_, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED,
                                         1, static_cast<unsigned>(audio.sample_rate_hz), 1, 200000);
      if (set < 0)
        return Error{device_, 0, std::string("snd_pcm_set_params: ") + snd_strerror(set)};
      rate_ = audio.sample_rate_hz;
    }
    const size_t chunk = static_cast<size_t>(kChunkS * audio.sample_rate_hz);
    for (size_t at = 0; at < audio.samples.size();) {
      if (interrupted()) {
        snd_pcm_drop(pcm_);
        snd_pcm_prepare(pcm_);
        return {};
      }
      const size_t n = std::min(chunk, audio.samples.size() - at);
      snd_pcm_sframes_t written =
          snd_pcm_writei(pcm_, audio.samples.data() + at, static_cast<snd_pcm_uframes_t>(n));
      if (written < 0) written = snd_pcm_recover(pcm_, static_cast<int>(written), 1);
      if (written < 0) {
        return Error{device_, 0,
                     std::string("snd_pcm_writei: ") + snd_strerror(static_cast<int>(written))};
      }
      at += static_cast<size_t>(written);
    }
    snd_pcm_drain(pcm_);
    snd_pcm_prepare(pcm_);
    return {};
  }
  std::string Describe() const override { return "alsa " + device_; }

 private:
  snd_pcm_t* pcm_;
  std::string device_;
  int rate_ = 0;
};

class WavSpeechOutput final : public SpeechOutput {
 public:
  explicit WavSpeechOutput(std::string dir) : dir_(std::move(dir)) {}

  Status Play(const PcmAudio& audio, std::string_view text, const std::function<bool()>&) override {
    char name[48];
    std::snprintf(name, sizeof name, "utterance_%05d", next_++);
    const std::string base = dir_ + "/" + name;
    if (auto written = WriteWavFile(base + ".wav", audio); !written) return written;
    std::ofstream(base + ".txt") << text << "\n";
    return {};
  }
  std::string Describe() const override { return "wav " + dir_; }

 private:
  std::string dir_;
  int next_ = 0;
};

// alsa-lib prints its own lines to standard error; the error returned says it once, clearly.
void QuietAlsa(const char*, int, const char*, int, const char*, ...) {}

}  // namespace

Result<std::unique_ptr<SpeechOutput>> OpenAlsaSpeechOutput(const std::string& device) {
  snd_lib_error_set_handler(&QuietAlsa);
  snd_pcm_t* pcm = nullptr;
  const int opened = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_PLAYBACK, 0);
  if (opened < 0) {
    return Error{"alsa " + device, 0, std::string("no audio output: ") + snd_strerror(opened)};
  }
  return std::unique_ptr<SpeechOutput>(std::make_unique<AlsaSpeechOutput>(pcm, device));
}

Result<std::unique_ptr<SpeechOutput>> OpenWavSpeechOutput(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return Error{
        dir, 0,
        "cannot create the speech folder: " + (ec ? ec.message() : std::string("not a folder"))};
  }
  return std::unique_ptr<SpeechOutput>(std::make_unique<WavSpeechOutput>(dir));
}

}  // namespace vt::hal
