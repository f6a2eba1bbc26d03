// A kiosk text not yet put in a language: a message of the catalogue and its placeholders'
// values. A part of the unit that has a line for the screen but not the screen's language (record
// mode, daemon/core/record_mode.h; the store's notice, daemon/core/session_recorder.h) hands
// this over, and whoever shows it formats it in its own language (Messages::Format): the screen
// in the session's, the journal in English (Messages::English()). No text is ever read back, so
// a rewording of English cannot stop a translation.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "config/message_id.h"

namespace vt::config {

// A placeholder's value: Format(kRepetitionCount, {{"count", "2"}, {"total", "5"}}). The value is
// a text, the same in every language ("2", an entry's name), or a message without placeholders
// that is said in the formatting language too ({"reason", MessageId::kStoreDiskFull}).
struct MessageArg {
  std::string_view name;  // without braces; a string literal, so a kept arg never dangles
  std::variant<std::string, MessageId> value;
};

struct MessageText {
  // Nothing to show.
  MessageText() = default;
  // `message` with its placeholders' values: {kRecordCountdownTitle, {{"seconds", "3"}}}.
  MessageText(MessageId message, std::vector<MessageArg> values = {})
      : id(message), args(std::move(values)) {}
  // A text no catalogue has (a library's error: "cannot write /var/lib/x: No space"), shown as
  // it is in every language.
  static MessageText Verbatim(std::string text) {
    MessageText out;
    out.verbatim = std::move(text);
    return out;
  }

  // Nothing to show: no message and no verbatim text.
  bool empty() const { return !id && verbatim.empty(); }

  std::optional<MessageId> id;   // none: the text is `verbatim`
  std::vector<MessageArg> args;  // with `id`: its placeholders' values
  std::string verbatim;          // without `id`: the text itself
};

}  // namespace vt::config
