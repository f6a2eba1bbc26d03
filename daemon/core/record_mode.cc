#include "daemon/core/record_mode.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include "config/message_catalogue.h"
#include "daemon/core/clock.h"
#include "daemon/core/demonstration_import.h"

namespace vt::daemon {
namespace {

// "2026-12-14T09:30:05+00:00" -> "recorded-20261214-093005": a folder name that sorts by time.
std::string EntryName(const std::string& timestamp) {
  std::string digits;
  for (const char c : timestamp.substr(0, 19)) {
    if (c >= '0' && c <= '9') digits += c;
  }
  return "recorded-" + digits.substr(0, 8) + "-" + digits.substr(8);
}

bool Pressed(const std::vector<hal::ButtonEvent>& buttons, hal::Button button) {
  for (const hal::ButtonEvent& event : buttons) {
    if (event.button == button) return true;
  }
  return false;
}

}  // namespace

config::MessageText RecordSavedText(const std::string& name, std::string_view arm,
                                    size_t constraints) {
  using config::MessageId;
  const std::string count = std::to_string(constraints);
  std::optional<MessageId> id;
  if (arm == "left") id = MessageId::kRecordSavedLeftArm;
  if (arm == "right") id = MessageId::kRecordSavedRightArm;
  if (arm == "both") id = MessageId::kRecordSavedBothArms;
  if (!id) {
    return config::MessageText::Verbatim(name + ": " + std::string(arm) + " arm, " + count +
                                         " constraint(s)");
  }
  return {*id, {{"name", name}, {"count", count}}};
}

RecordMode::RecordMode(const config::RecordConfig& config, ClockKind clock)
    : config_(config), clock_(clock) {}

bool RecordMode::Reconfigure(const config::RecordConfig& config) {
  if (active()) return false;
  config_ = config;
  return true;
}

void RecordMode::Begin(double now_s) {
  if (active()) return;
  phase_ = Phase::kCountdown;
  phase_since_s_ = now_s;
  std::fprintf(stderr, "vtherapistd: record: starting\n");
}

std::string RecordMode::title() const { return config::Messages::English()->Format(title_); }

std::string RecordMode::detail() const { return config::Messages::English()->Format(detail_); }

void RecordMode::Show(double now_s, config::MessageText title, config::MessageText detail) {
  phase_ = Phase::kResult;
  phase_since_s_ = now_s;
  title_ = std::move(title);
  detail_ = std::move(detail);
  std::fprintf(stderr, "vtherapistd: record: %s: %s\n", this->title().c_str(),
               this->detail().c_str());
}

void RecordMode::Tick(double now_s, const std::vector<hal::ButtonEvent>& buttons,
                      hal::SourceStatus status, const hal::BodyFrame& frame,
                      const std::vector<std::string>& joint_names) {
  using config::MessageId;
  switch (phase_) {
    case Phase::kOff:
      return;
    case Phase::kCountdown:
      if (Pressed(buttons, hal::Button::kStop)) {
        Show(now_s, {MessageId::kRecordNotSavedTitle}, {MessageId::kRecordCancelled});
        return;
      }
      if (now_s - phase_since_s_ >= config_.countdown_s) {
        phase_ = Phase::kCapturing;
        phase_since_s_ = now_s;
        capture_.emplace(joint_names, "recorded on the unit " + Timestamp(clock_, now_s));
        break;  // this tick's frame is the capture's first
      }
      title_ = {MessageId::kRecordCountdownTitle,
                {{"seconds",
                  config::WholeNumber(std::ceil(config_.countdown_s - (now_s - phase_since_s_)))}}};
      detail_ = {MessageId::kRecordCountdownHint};
      return;
    case Phase::kCapturing:
      break;
    case Phase::kResult:
      if (now_s - phase_since_s_ >= config_.result_s || !buttons.empty()) phase_ = Phase::kOff;
      return;
  }
  // Capturing. A sensor that drops out only pauses the capture: what came before is kept.
  if (Pressed(buttons, hal::Button::kStop)) {
    Finish(now_s, true);
    return;
  }
  if (status == hal::SourceStatus::kNewFrame) capture_->Add(frame);
  const double elapsed = now_s - phase_since_s_;
  if (Pressed(buttons, hal::Button::kStart) || elapsed >= config_.seconds ||
      status == hal::SourceStatus::kEnded) {
    Finish(now_s, false);
    return;
  }
  title_ = {MessageId::kRecordingTitle};
  detail_ = {status == hal::SourceStatus::kDisconnected ? MessageId::kRecordingProgressNoSensor
                                                        : MessageId::kRecordingProgress,
             {{"elapsed", config::WholeNumber(std::floor(elapsed))},
              {"limit", config::WholeNumber(config_.seconds)}}};
}

void RecordMode::Finish(double now_s, bool cancelled) {
  using config::MessageId;
  using config::MessageText;
  StreamCapture capture = std::move(*capture_);
  capture_.reset();
  const MessageText not_saved{MessageId::kRecordNotSavedTitle};
  if (cancelled) {
    Show(now_s, not_saved, {MessageId::kRecordCancelled});
    return;
  }
  if (capture.frames() < 2) {
    Show(now_s, not_saved, {MessageId::kRecordNobodySeen});
    return;
  }
  // The errors below are a library's words with a path or the OS's reason, which no catalogue
  // has: shown as they are.
  bool could_not_write = false;
  auto motion = FitCapturedStream(capture, "vtherapistd", &could_not_write);
  if (!motion) {
    Show(now_s, not_saved,
         MessageText::Verbatim(could_not_write ? motion.error().Message() : motion.error().reason));
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(config_.library, ec);
  DemonstrationOptions options;
  options.library = config_.library;
  options.name = EntryName(Timestamp(clock_, now_s));
  options.source = capture.stream().Metadata("source");
  auto saved = SaveDemonstration(*motion, options);
  if (!saved) {
    Show(now_s, not_saved, MessageText::Verbatim(saved.error().Message()));
    return;
  }
  saved_.push_back(options.name);
  Show(now_s, {MessageId::kRecordSavedTitle},
       RecordSavedText(options.name, saved->entry.arm, saved->entry.constraints.size()));
}

}  // namespace vt::daemon
