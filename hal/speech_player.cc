#include "hal/speech_player.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/loop_core.h"

namespace vt::hal {

SpeechPlayer::SpeechPlayer(std::unique_ptr<SpeechOutput> output, SpeechOptions options,
                           double volume)
    : output_(std::move(output)),
      options_(std::move(options)),
      volume_(std::clamp(volume, 0.0, 1.0)),
      thread_(&SpeechPlayer::Run, this) {}

SpeechPlayer::~SpeechPlayer() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    slot_.reset();
  }
  wake_.notify_one();
  thread_.join();
}

void SpeechPlayer::Say(std::string text, std::string language) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (slot_ || speaking_) ++replaced_;
    slot_ = Utterance{std::move(text), std::move(language)};
  }
  wake_.notify_one();
}

void SpeechPlayer::Run() {
  StayOffTheLoopCore();  // synthesis takes milliseconds of CPU a word
  for (;;) {
    Utterance utterance;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || slot_.has_value(); });
      if (stop_) break;
      utterance = std::move(*slot_);
      slot_.reset();
      speaking_ = true;
    }
    const std::string& text = utterance.text;
    SpeechOptions options = options_;
    if (!utterance.language.empty()) options.language = utterance.language;
    Status status;
    auto audio = SynthesizeSpeech(text, options);
    if (!audio) {
      status = audio.error();
    } else {
      if (volume_ < 1.0) {
        for (int16_t& sample : audio->samples) {
          sample = static_cast<int16_t>(std::lround(sample * volume_));
        }
      }
      // Cut off by a newer text or by stopping.
      auto interrupted = [this] {
        const std::lock_guard<std::mutex> lock(mutex_);
        return stop_ || slot_.has_value();
      };
      if (!interrupted()) status = output_->Play(*audio, text, interrupted);
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      speaking_ = false;
      if (!status.ok() && !failure_) failure_ = status.error();
      // A text replaced before or while it was spoken was counted by Say.
      if (status.ok() && !slot_) ++spoken_;
    }
    idle_.notify_all();
  }
  idle_.notify_all();
}

int64_t SpeechPlayer::spoken() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return spoken_;
}

int64_t SpeechPlayer::replaced() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return replaced_;
}

std::optional<Error> SpeechPlayer::TakeFailure() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Error> failure = std::move(failure_);
  failure_.reset();
  return failure;
}

void SpeechPlayer::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return stop_ || (!slot_ && !speaking_); });
}

}  // namespace vt::hal
