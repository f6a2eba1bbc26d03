// The buttons interface: how a patient starts and stops a session without a keyboard (DESIGN.md,
// "hal/"). Backends: GPIO lines through libgpiod (hal/gpiod_buttons.h) and a script of presses
// for development and tests (hal/scripted_buttons.h); chosen by configuration.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vt::hal {

// The appliance's two physical buttons.
enum class Button { kStart, kStop };

// How long a press was held: kLong once it reached the backend's long-press threshold.
enum class PressKind { kShort, kLong };

// One debounced press. A press yields exactly one event: kShort when it is released before the
// long-press threshold, kLong when the hold reaches it (and nothing more on release).
struct ButtonEvent {
  Button button = Button::kStart;
  PressKind kind = PressKind::kShort;
  // When the press was recognised, seconds on the caller's clock (the `now_s` Poll is given):
  // the release for kShort, the moment the hold reached the threshold for kLong.
  double time_s = 0.0;

  bool operator==(const ButtonEvent&) const = default;
};

// What one Poll found.
enum class ButtonsStatus {
  kOk,            // The buttons work; `events` got whatever was pressed since the last Poll.
  kDisconnected,  // The device is gone or not there yet; no events. It may come back.
};

// "start" or "stop", as configuration files and logs spell it.
constexpr std::string_view ButtonName(Button button) {
  switch (button) {
    case Button::kStart:
      return "start";
    case Button::kStop:
      return "stop";
  }
  return "unknown";
}

// The button ButtonName spells `name`, if any (exact, lowercase).
constexpr std::optional<Button> ButtonFromName(std::string_view name) {
  if (name == "start") return Button::kStart;
  if (name == "stop") return Button::kStop;
  return std::nullopt;
}

// "short" or "long".
constexpr std::string_view PressKindName(PressKind kind) {
  switch (kind) {
    case PressKind::kShort:
      return "short";
    case PressKind::kLong:
      return "long";
  }
  return "unknown";
}

// "ok" or "disconnected", for logs and status screens.
constexpr std::string_view ButtonsStatusName(ButtonsStatus status) {
  switch (status) {
    case ButtonsStatus::kOk:
      return "ok";
    case ButtonsStatus::kDisconnected:
      return "disconnected";
  }
  return "unknown";
}

// A source of button presses. Owned by the daemon and used from its loop thread only.
class Buttons {
 public:
  virtual ~Buttons() = default;
  Buttons(const Buttons&) = delete;
  Buttons& operator=(const Buttons&) = delete;

  // Appends to `events` (caller-owned, never cleared) every press recognised by `now_s`
  // (seconds, the caller's steady clock, non-decreasing), in time order within the call (a press
  // recognised by a later call may be dated up to the debounce time earlier). Non-blocking and
  // never throws; a null `events` or a `now_s` that is not finite or went backwards yields none.
  virtual ButtonsStatus Poll(double now_s, std::vector<ButtonEvent>* events) = 0;

  // What the buttons are, for status screens and logs, e.g. "scripted buttons from FILE".
  virtual std::string Describe() const = 0;

  // Why the last Poll said kDisconnected, naming the device and the cause; empty while kOk.
  virtual std::string LastError() const { return {}; }

 protected:
  Buttons() = default;
  // Backends may be move-only; moving through a base reference is still impossible.
  Buttons(Buttons&&) = default;
  Buttons& operator=(Buttons&&) = default;
};

}  // namespace vt::hal
