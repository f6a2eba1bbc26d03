#include "daemon/core/record_mode.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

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

void RecordMode::Show(double now_s, std::string title, std::string detail) {
  phase_ = Phase::kResult;
  phase_since_s_ = now_s;
  title_ = std::move(title);
  detail_ = std::move(detail);
  std::fprintf(stderr, "vtherapistd: record: %s: %s\n", title_.c_str(), detail_.c_str());
}

void RecordMode::Tick(double now_s, const std::vector<hal::ButtonEvent>& buttons,
                      hal::SourceStatus status, const hal::BodyFrame& frame,
                      const std::vector<std::string>& joint_names) {
  char text[160];
  switch (phase_) {
    case Phase::kOff:
      return;
    case Phase::kCountdown:
      if (Pressed(buttons, hal::Button::kStop)) {
        Show(now_s, "Not saved", "Recording cancelled");
        return;
      }
      if (now_s - phase_since_s_ >= config_.countdown_s) {
        phase_ = Phase::kCapturing;
        phase_since_s_ = now_s;
        capture_.emplace(joint_names, "recorded on the unit " + Timestamp(clock_, now_s));
        break;  // this tick's frame is the capture's first
      }
      std::snprintf(text, sizeof text, "Recording in %.0f",
                    std::ceil(config_.countdown_s - (now_s - phase_since_s_)));
      title_ = text;
      detail_ = "Stand still, then show the exercise once";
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
  title_ = "Recording";
  std::snprintf(text, sizeof text, "%.0f s of %.0f: press START when done%s", std::floor(elapsed),
                config_.seconds,
                status == hal::SourceStatus::kDisconnected ? " (sensor disconnected)" : "");
  detail_ = text;
}

void RecordMode::Finish(double now_s, bool cancelled) {
  StreamCapture capture = std::move(*capture_);
  capture_.reset();
  if (cancelled) {
    Show(now_s, "Not saved", "Recording cancelled");
    return;
  }
  if (capture.frames() < 2) {
    Show(now_s, "Not saved", "Nobody was seen during the recording");
    return;
  }
  bool could_not_write = false;
  auto motion = FitCapturedStream(capture, "vtherapistd", &could_not_write);
  if (!motion) {
    Show(now_s, "Not saved", could_not_write ? motion.error().Message() : motion.error().reason);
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
    Show(now_s, "Not saved", saved.error().Message());
    return;
  }
  saved_.push_back(options.name);
  const std::string arm = saved->entry.arm == "both" ? "both arms" : saved->entry.arm + " arm";
  std::string detail = options.name + ": " + arm + ", " +
                       std::to_string(saved->entry.constraints.size()) + " constraint(s)";
  Show(now_s, "Exercise saved", detail);
}

}  // namespace vt::daemon
