// Software debouncing and long-press detection for one button: pure logic with time passed in,
// shared by the GPIO backend and the scripted one, so bouncing contacts are handled and tested in
// one place.
#pragma once

#include <string>
#include <vector>

#include "hal/buttons.h"

namespace vt::hal {

// The times a configuration sets ([buttons] debounce_ms and long_press_ms, which config/ reads
// with these), milliseconds: the one default and the one range of each. Mechanical push buttons
// settle within 5-20 ms; 30 ms leaves margin yet feels instant. DebounceOptions::Validate's own
// limits are wider (0 ms is valid there: tests and scripts that want raw presses).
inline constexpr int kDefaultDebounceMs = 30;
inline constexpr int kMinDebounceMs = 1;
inline constexpr int kMaxDebounceMs = 500;
inline constexpr int kDefaultLongPressMs = 1500;
inline constexpr int kMinLongPressMs = 100;
inline constexpr int kMaxLongPressMs = 60000;

struct DebounceOptions {
  // How long the raw level must stay unchanged to count, seconds, in [0, 1].
  double debounce_s = kDefaultDebounceMs / 1000.0;
  // How long a press must be held to be a long press, seconds, in (debounce_s, 60].
  double long_press_s = kDefaultLongPressMs / 1000.0;

  // Whether the ranges above hold (both finite); when not, says why in `reason` (may be null).
  bool Validate(std::string* reason) const;
};

// Turns raw edges of one button into debounced presses. The rules:
//  - The raw level is a step function of the edges fed. A stretch of it shorter than debounce_s
//    is a bounce and is ignored; the debounced level follows the raw level once the raw level has
//    stayed unchanged for debounce_s, dated at the edge that began that stretch. So a burst of
//    bounces gives one press starting at its last edge, and a glitch during a hold changes
//    nothing.
//  - A press held for long_press_s (debounced) gives one kLong event dated press + long_press_s,
//    reported as soon as that is known: at once, or up to debounce_s later when the contact is
//    bouncing at that moment. Its release then gives nothing.
//  - A shorter press gives one kShort event dated at its (debounced) release.
//  - A press in progress at Reset gives nothing, so a button held when a device (re)opens, or a
//    stuck one, is no press.
// Times are seconds on one clock; one going backwards counts as the latest time seen instead,
// and non-finite ones are ignored. Comparisons allow 1 ns of rounding. Not thread-safe.
class ButtonDebouncer {
 public:
  // Starts released at time -infinity. Throws std::invalid_argument (at start-up) when `options`
  // are invalid (DebounceOptions::Validate).
  explicit ButtonDebouncer(Button button, DebounceOptions options = {});

  // Forgets everything: the raw and debounced level are `pressed` from `time_s` on, the pending
  // events are dropped, and a press in progress gives no event.
  void Reset(double time_s, bool pressed);

  // The raw level became `pressed` at `time_s` (true = the button is pushed, active level
  // already applied). An edge to the level it already has is ignored.
  void Edge(double time_s, bool pressed);

  // Appends the events recognised by `now_s` (time order) and advances the clock to `now_s`.
  // `events` may be null to discard them.
  void Poll(double now_s, std::vector<ButtonEvent>* events);

  // The debounced level as of the last Edge or Poll: whether a press is in progress.
  bool pressed() const { return stable_pressed_; }
  // Released, raw and debounced, with no event waiting for Poll: nothing more will come without
  // a new edge.
  bool idle() const { return !stable_pressed_ && !raw_pressed_ && pending_.empty(); }

  Button button() const { return button_; }
  const DebounceOptions& options() const { return options_; }

 private:
  // Applies everything that is known once the clock reads `time_s` (>= clock_s_).
  void Advance(double time_s);
  // Reports a long press when the debounced level is known to have been pressed long enough.
  void CheckLongPress();
  // `time_s` if finite, raised to the clock; NaN stays NaN.
  double Clamp(double time_s) const;

  Button button_;
  DebounceOptions options_;

  double clock_s_;            // The latest time seen.
  bool raw_pressed_ = false;  // The raw level and when it last changed.
  double raw_since_s_;
  bool stable_pressed_ = false;  // The debounced level and when it last changed.
  double stable_since_s_;
  bool press_reported_ = false;  // The press in progress already gave its event (or is muted).
  std::vector<ButtonEvent> pending_;
};

}  // namespace vt::hal
