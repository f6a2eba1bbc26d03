#include "hal/button_debouncer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vt::hal {
namespace {

// Times like 1.03 - 1.0 come out a hair under 0.03; durations this close to a threshold count
// as reaching it.
constexpr double kToleranceS = 1e-9;
constexpr double kMaxDebounceS = 1.0;
constexpr double kMaxLongPressS = 60.0;
constexpr double kNever = -std::numeric_limits<double>::infinity();

}  // namespace

bool DebounceOptions::Validate(std::string* reason) const {
  auto fail = [reason](const char* why) {
    if (reason != nullptr) *reason = why;
    return false;
  };
  if (!(debounce_s >= 0.0 && debounce_s <= kMaxDebounceS)) {
    return fail("debounce time must be between 0 and 1 s");
  }
  if (!(long_press_s > debounce_s && long_press_s <= kMaxLongPressS)) {
    return fail("long-press time must be longer than the debounce time and at most 60 s");
  }
  return true;
}

ButtonDebouncer::ButtonDebouncer(Button button, DebounceOptions options)
    : button_(button),
      options_(options),
      clock_s_(kNever),
      raw_since_s_(kNever),
      stable_since_s_(kNever) {
  std::string reason;
  if (!options_.Validate(&reason)) throw std::invalid_argument("ButtonDebouncer: " + reason);
}

double ButtonDebouncer::Clamp(double time_s) const {
  if (!std::isfinite(time_s)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(time_s, clock_s_);
}

void ButtonDebouncer::Reset(double time_s, bool pressed) {
  const double t = std::isfinite(time_s) ? time_s : clock_s_;
  clock_s_ = t;
  raw_pressed_ = stable_pressed_ = pressed;
  raw_since_s_ = stable_since_s_ = t;
  press_reported_ = pressed;  // A hold already in progress is not a press.
  pending_.clear();
}

void ButtonDebouncer::Edge(double time_s, bool pressed) {
  const double t = Clamp(time_s);
  if (std::isnan(t)) return;
  // Whatever became certain before this edge happened first.
  Advance(t);
  if (pressed == raw_pressed_) return;
  raw_pressed_ = pressed;
  raw_since_s_ = t;
}

void ButtonDebouncer::Poll(double now_s, std::vector<ButtonEvent>* events) {
  const double t = Clamp(now_s);
  if (!std::isnan(t)) Advance(t);
  if (events != nullptr) events->insert(events->end(), pending_.begin(), pending_.end());
  pending_.clear();
}

void ButtonDebouncer::CheckLongPress() {
  if (!stable_pressed_ || press_reported_) return;
  // While the raw level is released the hold is certain only up to that edge: the release may
  // yet turn out to be real.
  const double held_until_s = raw_pressed_ ? clock_s_ : raw_since_s_;
  if (held_until_s - stable_since_s_ + kToleranceS >= options_.long_press_s) {
    pending_.push_back({button_, PressKind::kLong, stable_since_s_ + options_.long_press_s});
    press_reported_ = true;
  }
}

void ButtonDebouncer::Advance(double time_s) {
  clock_s_ = time_s;
  CheckLongPress();
  if (raw_pressed_ == stable_pressed_) return;
  if (clock_s_ - raw_since_s_ + kToleranceS < options_.debounce_s) return;
  // The raw stretch since raw_since_s_ lasted long enough: it is the debounced level now.
  if (stable_pressed_ && !press_reported_) {
    // CheckLongPress above saw the hold end at this release, shorter than long_press_s.
    pending_.push_back({button_, PressKind::kShort, raw_since_s_});
  }
  stable_pressed_ = raw_pressed_;
  stable_since_s_ = raw_since_s_;
  press_reported_ = false;
  CheckLongPress();  // A press confirmed late may already have been held long enough.
}

}  // namespace vt::hal
