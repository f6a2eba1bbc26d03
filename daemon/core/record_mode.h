// Recording an exercise on the unit (issue #8; the paper's programming by demonstration, §3): a
// long START press while idle, a countdown, the capture of the body source, then the rest
// trimmed, the analysis and, when the motion can be played, a new library entry
// (daemon/core/demonstration_import.h); the result stays on the screen for a while. START ends
// the capture early, STOP cancels it. Driven tick by tick with the time passed in; never throws.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/daemon_config.h"
#include "config/message_text.h"
#include "daemon/core/stream_capture.h"
#include "daemon/store/records.h"
#include "hal/body_frame.h"
#include "hal/body_source.h"
#include "hal/buttons.h"

namespace vt::daemon {

// The line under "Exercise saved" for the entry `name` with the moving `arm` ("left", "right",
// "both") and `constraints` rules: kRecordSavedLeftArm, ...; another arm ("none") as English
// words, as no catalogue has them ("name: none arm, 0 constraint(s)").
config::MessageText RecordSavedText(const std::string& name, std::string_view arm,
                                    size_t constraints);

class RecordMode {
 public:
  enum class Phase { kOff, kCountdown, kCapturing, kResult };

  RecordMode(const config::RecordConfig& config, ClockKind clock);
  // Takes `config` for the next recording (between recordings only; false otherwise).
  bool Reconfigure(const config::RecordConfig& config);

  // Starts the countdown (from kOff; ignored otherwise).
  void Begin(double now_s);
  // One tick: the presses since the last one, the body source's status and, for kNewFrame, its
  // frame with the source's joint names.
  void Tick(double now_s, const std::vector<hal::ButtonEvent>& buttons, hal::SourceStatus status,
            const hal::BodyFrame& frame, const std::vector<std::string>& joint_names);

  Phase phase() const { return phase_; }
  bool active() const { return phase_ != Phase::kOff; }
  // What the screen says, for it to put in its language: "Recording in 3" / "Recording" /
  // "Exercise saved" / "Not saved", and the line under it (a library's error as it is).
  const config::MessageText& title_message() const { return title_; }
  const config::MessageText& detail_message() const { return detail_; }
  // The same in built-in English, for the journal and STATUS=.
  std::string title() const;
  std::string detail() const;
  // The entries saved since start, by name.
  const std::vector<std::string>& saved() const { return saved_; }

 private:
  void Finish(double now_s, bool cancelled);
  void Show(double now_s, config::MessageText title, config::MessageText detail);

  config::RecordConfig config_;
  ClockKind clock_;
  Phase phase_ = Phase::kOff;
  double phase_since_s_ = 0;
  std::optional<StreamCapture> capture_;
  config::MessageText title_;
  config::MessageText detail_;
  std::vector<std::string> saved_;
};

}  // namespace vt::daemon
