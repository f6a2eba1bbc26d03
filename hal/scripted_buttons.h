// Buttons pressed by a script instead of a patient: the development backend that lets the whole
// appliance, and its tests, run without GPIO (DESIGN.md, "hal/").
//
// Script format, one entry a line:
//   <time_s> <button> <action>      e.g. "1.0 start tap"
// - time_s: seconds after the first Poll, a decimal number >= 0; never less than the line before.
// - button: `start` or `stop`.
// - action: `tap` (a short press, reported at time_s), `long` (a long press, reported at time_s),
//   `down` or `up` (a raw edge of the contact, which goes through the debouncer like a GPIO edge
//   does, so a script can bounce; a button must be up before `down` and down before `up`).
// Fields are separated by blanks; `#` starts a comment to the end of the line; blank lines are
// ignored. Any error is reported as file:line: reason.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "hal/button_debouncer.h"
#include "hal/buttons.h"

namespace vt::hal {

// What one script entry does to its button (see the format above).
enum class ScriptAction { kTap, kLong, kDown, kUp };

// One line of a button script.
struct ButtonScriptEntry {
  double time_s = 0.0;  // Seconds after the first Poll, finite, >= 0.
  Button button = Button::kStart;
  ScriptAction action = ScriptAction::kTap;
  int line = 0;  // Where it came from in its file, 1-based; 0 when built in code.
};

// Parses a script; `file` names it in errors. The entries come in file order.
Result<std::vector<ButtonScriptEntry>> ParseButtonScript(std::string_view text,
                                                         std::string_view file);

// Reads and parses the script at `path`; a missing or unreadable file is an error naming it.
Result<std::vector<ButtonScriptEntry>> ReadButtonScriptFile(const std::string& path);

// Plays a button script against the caller's clock. The first Poll fixes the start: script time 0
// is that `now_s`; each Poll reports what is due by then. Taps and long presses are reported as
// scripted; down/up edges are debounced (ButtonDebouncer) with `options`. Not thread-safe.
class ScriptedButtons : public Buttons {
 public:
  // Plays `script`; `name` says where it came from, for Describe(). Throws std::invalid_argument
  // (at start-up, never from Poll) when `options` are invalid or the script breaks a rule of the
  // format (times finite, >= 0 and non-decreasing; down and up alternating, down first).
  explicit ScriptedButtons(std::vector<ButtonScriptEntry> script, DebounceOptions options = {},
                           std::string name = "an in-memory script");

  // Reads the script at `path` and plays it; read, parse and option errors are returned (file,
  // line, reason).
  static Result<std::unique_ptr<ScriptedButtons>> Open(const std::string& path,
                                                       DebounceOptions options = {});

  // Always kOk: a script does not vanish. Appends the events due by `now_s`, in time order.
  ButtonsStatus Poll(double now_s, std::vector<ButtonEvent>* events) override;

  // "scripted buttons from NAME (N entries)".
  std::string Describe() const override;

  // Whether every entry has been played and no debounced press is still in progress.
  bool finished() const;

  const std::vector<ButtonScriptEntry>& script() const { return script_; }

 private:
  std::vector<ButtonScriptEntry> script_;
  std::string name_;
  std::array<ButtonDebouncer, 2> debouncers_;  // Indexed by Button.

  bool started_ = false;
  double start_now_s_ = 0.0;
  double last_now_s_ = 0.0;
  size_t next_entry_ = 0;  // The first entry not yet played.
};

}  // namespace vt::hal
