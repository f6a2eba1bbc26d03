#include "hal/scripted_buttons.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <utility>

#include "base/c_handle.h"

namespace vt::hal {
namespace {

// A script time equal to the clock up to rounding (start + 1.0 vs a tick's now_s) is due.
constexpr double kDueToleranceS = 1e-9;
constexpr std::string_view kBlanks = " \t\r";
constexpr std::string_view kUsage = "expected '<time_s> <start|stop> <tap|long|down|up>'";

size_t Index(Button button) { return button == Button::kStart ? 0 : 1; }

std::string Quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

std::string FormatSeconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

// The rules that span lines: times never decrease, and down/up alternate per button.
class ScriptChecker {
 public:
  // Empty when `entry` may follow the entries checked before; otherwise why not.
  std::string Check(const ButtonScriptEntry& entry) {
    if (!std::isfinite(entry.time_s) || entry.time_s < 0.0) {
      return "time must be a finite number of seconds >= 0";
    }
    if (entry.time_s < previous_time_s_) {
      return "time " + FormatSeconds(entry.time_s) + " is before the previous entry's " +
             FormatSeconds(previous_time_s_) + " (times must not decrease)";
    }
    bool& down = down_[Index(entry.button)];
    const std::string name(ButtonName(entry.button));
    if (entry.action == ScriptAction::kDown) {
      if (down) return name + " is already down";
      down = true;
    } else if (entry.action == ScriptAction::kUp) {
      if (!down) return name + " is not down";
      down = false;
    }
    previous_time_s_ = entry.time_s;
    return {};
  }

 private:
  double previous_time_s_ = 0.0;
  std::array<bool, 2> down_ = {false, false};
};

std::optional<ScriptAction> ActionFromName(std::string_view name) {
  if (name == "tap") return ScriptAction::kTap;
  if (name == "long") return ScriptAction::kLong;
  if (name == "down") return ScriptAction::kDown;
  if (name == "up") return ScriptAction::kUp;
  return std::nullopt;
}

// Splits `line` at blanks into at most `fields.size()` fields; returns how many there were.
size_t SplitFields(std::string_view line, std::array<std::string_view, 4>& fields) {
  size_t count = 0;
  while (true) {
    const size_t begin = line.find_first_not_of(kBlanks);
    if (begin == std::string_view::npos) return count;
    line.remove_prefix(begin);
    const size_t end = std::min(line.find_first_of(kBlanks), line.size());
    if (count < fields.size()) fields[count] = line.substr(0, end);
    ++count;
    line.remove_prefix(end);
  }
}

// Parses one non-comment line into `entry`; returns why not, or empty.
std::string ParseEntry(std::string_view line, ButtonScriptEntry& entry) {
  std::array<std::string_view, 4> fields;
  const size_t count = SplitFields(line, fields);
  if (count < 3) return std::string(kUsage) + ", got " + std::to_string(count) + " field(s)";
  if (count > 3) return "unexpected field " + Quoted(fields[3]) + " after the action";

  const std::string_view time = fields[0];
  const auto [end, error] = std::from_chars(time.data(), time.data() + time.size(), entry.time_s);
  if (error != std::errc() || end != time.data() + time.size() || !std::isfinite(entry.time_s) ||
      entry.time_s < 0.0) {
    return "bad time " + Quoted(time) + " (seconds, a number >= 0)";
  }
  const std::optional<Button> button = ButtonFromName(fields[1]);
  if (!button) return "unknown button " + Quoted(fields[1]) + " (start or stop)";
  entry.button = *button;
  const std::optional<ScriptAction> action = ActionFromName(fields[2]);
  if (!action) return "unknown action " + Quoted(fields[2]) + " (tap, long, down or up)";
  entry.action = *action;
  return {};
}

}  // namespace

Result<std::vector<ButtonScriptEntry>> ParseButtonScript(std::string_view text,
                                                         std::string_view file) {
  std::vector<ButtonScriptEntry> script;
  ScriptChecker checker;
  int number = 0;
  while (!text.empty()) {
    ++number;
    const size_t newline = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, newline);
    text.remove_prefix(std::min(newline + 1, text.size()));
    line = line.substr(0, std::min(line.find('#'), line.size()));
    if (line.find_first_not_of(kBlanks) == std::string_view::npos) continue;

    ButtonScriptEntry entry;
    entry.line = number;
    std::string reason = ParseEntry(line, entry);
    if (reason.empty()) reason = checker.Check(entry);
    if (!reason.empty()) return Error{std::string(file), number, std::move(reason)};
    script.push_back(entry);
  }
  return script;
}

Result<std::vector<ButtonScriptEntry>> ReadButtonScriptFile(const std::string& path) {
  UniqueFile f(std::fopen(path.c_str(), "rb"));
  if (f == nullptr) {
    return Error{path, 0, std::string("cannot open: ") + std::strerror(errno)};
  }
  std::string text;
  std::array<char, 4096> chunk;
  size_t n = 0;
  while ((n = std::fread(chunk.data(), 1, chunk.size(), f.get())) > 0) text.append(chunk.data(), n);
  if (std::ferror(f.get())) {
    return Error{path, 0, std::string("cannot read: ") + std::strerror(errno)};
  }
  return ParseButtonScript(text, path);
}

ScriptedButtons::ScriptedButtons(std::vector<ButtonScriptEntry> script, DebounceOptions options,
                                 std::string name)
    : script_(std::move(script)),
      name_(std::move(name)),
      debouncers_{ButtonDebouncer(Button::kStart, options),
                  ButtonDebouncer(Button::kStop, options)} {
  ScriptChecker checker;
  for (size_t i = 0; i < script_.size(); ++i) {
    const std::string reason = checker.Check(script_[i]);
    if (!reason.empty()) {
      throw std::invalid_argument("ScriptedButtons: entry " + std::to_string(i) + ": " + reason);
    }
  }
}

Result<std::unique_ptr<ScriptedButtons>> ScriptedButtons::Open(const std::string& path,
                                                               DebounceOptions options) {
  std::string reason;
  if (!options.Validate(&reason)) return Error{path, 0, reason};
  auto script = ReadButtonScriptFile(path);
  if (!script.ok()) return script.error();
  return std::make_unique<ScriptedButtons>(std::move(script).value(), options, path);
}

ButtonsStatus ScriptedButtons::Poll(double now_s, std::vector<ButtonEvent>* events) {
  if (events == nullptr || !std::isfinite(now_s)) return ButtonsStatus::kOk;
  if (!started_) {
    started_ = true;
    start_now_s_ = last_now_s_ = now_s;
  }
  if (now_s < last_now_s_) return ButtonsStatus::kOk;
  last_now_s_ = now_s;

  const auto first_new = static_cast<std::ptrdiff_t>(events->size());
  for (; next_entry_ < script_.size(); ++next_entry_) {
    const ButtonScriptEntry& entry = script_[next_entry_];
    const double time_s = start_now_s_ + entry.time_s;
    if (time_s > now_s + kDueToleranceS) break;
    ButtonDebouncer& debouncer = debouncers_[Index(entry.button)];
    switch (entry.action) {
      case ScriptAction::kTap:
        events->push_back({entry.button, PressKind::kShort, time_s});
        break;
      case ScriptAction::kLong:
        events->push_back({entry.button, PressKind::kLong, time_s});
        break;
      case ScriptAction::kDown:
      case ScriptAction::kUp:
        debouncer.Edge(time_s, entry.action == ScriptAction::kDown);
        break;
    }
  }
  for (ButtonDebouncer& debouncer : debouncers_) debouncer.Poll(now_s, events);
  // Scripted presses and debounced ones, and the two buttons, interleave by time.
  std::stable_sort(events->begin() + first_new, events->end(),
                   [](const ButtonEvent& a, const ButtonEvent& b) { return a.time_s < b.time_s; });
  return ButtonsStatus::kOk;
}

std::string ScriptedButtons::Describe() const {
  return "scripted buttons from " + name_ + " (" + std::to_string(script_.size()) + " entries)";
}

bool ScriptedButtons::finished() const {
  return next_entry_ == script_.size() &&
         std::all_of(debouncers_.begin(), debouncers_.end(),
                     [](const ButtonDebouncer& debouncer) { return debouncer.idle(); });
}

}  // namespace vt::hal
