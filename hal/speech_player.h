// Spoken guidance off the loop's thread (issue #21): the loop says a text and returns at once;
// this thread synthesises it (hal/speech_synthesis.h) and plays it (hal/speech_output.h). One
// slot, newest wins: a text not yet spoken is replaced by a newer one, and one being spoken is
// cut off when the newer arrives (a countdown's "2" is stale once "1" is due), so speech never
// lags the screen and never queues up.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "base/result.h"
#include "hal/speech_output.h"
#include "hal/speech_synthesis.h"

namespace vt::hal {

class SpeechPlayer {
 public:
  // `volume` in [0, 1] scales the samples. Starts the thread.
  SpeechPlayer(std::unique_ptr<SpeechOutput> output, SpeechOptions options, double volume);
  // Drops what is waiting, cuts off what is playing, joins.
  ~SpeechPlayer();
  SpeechPlayer(const SpeechPlayer&) = delete;
  SpeechPlayer& operator=(const SpeechPlayer&) = delete;

  // Speaks `text` as soon as the thread can, replacing a text not yet spoken and cutting off one
  // being spoken; in `language` (an espeak-ng language code) when not empty, else the options'.
  // Never waits.
  void Say(std::string text, std::string language = {});

  // Texts spoken to the end (or written), texts replaced or cut off.
  int64_t spoken() const;
  int64_t replaced() const;
  // The first failure since the last call (synthesis or output), if any.
  std::optional<Error> TakeFailure();
  // Waits until nothing is waiting or being spoken (tests).
  void Drain();
  std::string Describe() const { return output_->Describe(); }

 private:
  void Run();

  std::unique_ptr<SpeechOutput> output_;
  SpeechOptions options_;
  double volume_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  struct Utterance {
    std::string text;
    std::string language;
  };
  std::optional<Utterance> slot_;
  bool speaking_ = false;
  bool stop_ = false;
  int64_t spoken_ = 0;
  int64_t replaced_ = 0;
  std::optional<Error> failure_;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace vt::hal
