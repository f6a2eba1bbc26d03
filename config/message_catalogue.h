// The kiosk's texts in each language it speaks (issue #21): English built in
// (config/message_id.h), and one catalogue file per other language in a folder, named by its
// language code (config/messages/de.toml, es.toml, fr.toml). A file holds one key per message,
// every key of English, each a string with exactly English's placeholders:
//   countdown_line = "Machen Sie sich bereit: {seconds}"
// A file that breaks any of that is refused whole, each problem reported with the file and line,
// and its language falls back to English; an en.toml, when there, rewords the built-in English
// the same way. Immutable once loaded: shared read-only by the session, the screen and the voice.
#pragma once

#include <array>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "config/message_id.h"
#include "config/message_text.h"
#include "motion/feedback_phrase.h"

namespace vt::config {

// The texts of one language.
class Messages {
 public:
  // Built-in English.
  static std::shared_ptr<const Messages> English();
  // `texts` in MessageId order (checked by the loader).
  Messages(std::string language, std::array<std::string, kMessageCount> texts);

  // The language code ("de").
  const std::string& language() const { return language_; }
  // The text with its placeholders unfilled.
  std::string_view Text(MessageId id) const { return texts_[static_cast<int>(id)]; }
  // The text with each "{name}" of `args` replaced by its value, a message value by that
  // message's text in this language (placeholders without an argument are left as they are).
  std::string Format(MessageId id, std::initializer_list<MessageArg> args = {}) const;
  // `text` in this language: its message formatted with its values, or its verbatim text.
  std::string Format(const MessageText& text) const;
  // A compliance phrase's text; empty for kNone.
  std::string_view Phrase(motion::FeedbackPhrase phrase) const;
  // A repetition's score text, its band then its advice ("Good. Keep your elbow straight."): in
  // English the same as motion::RepetitionMetrics::score_text.
  std::string ScoreText(motion::FeedbackPhrase band, motion::FeedbackPhrase advice) const;

 private:
  std::string language_;
  std::array<std::string, kMessageCount> texts_;
};

// `value` rounded to a whole number, as a placeholder's value ("87"; the same in every
// language the catalogue has).
std::string WholeNumber(double value);

// The placeholders of `text` ("{count} of {total}" -> {"count", "total"}), sorted, each once; an
// error (no file, line 0) names a brace that is not part of one.
Result<std::vector<std::string>> MessagePlaceholders(std::string_view text);

// Every loaded language, English always among them.
class MessageCatalogue {
 public:
  MessageCatalogue();  // English alone
  void Add(std::shared_ptr<const Messages> messages);

  // The texts of `language` ("de", or "de-ch" when that file is there, else "de"); null when
  // neither was loaded.
  std::shared_ptr<const Messages> Find(std::string_view language) const;
  // Find(language), else English.
  std::shared_ptr<const Messages> ForLanguage(std::string_view language) const;
  // The codes loaded, sorted ("de", "en", "es", "fr").
  std::vector<std::string> languages() const;

 private:
  std::map<std::string, std::shared_ptr<const Messages>, std::less<>> by_language_;
};

// Reads one catalogue file; its language is the file's name without ".toml". Errors carry the
// file and the key's line, every problem of the file in `all_errors` (may be null).
Result<std::shared_ptr<const Messages>> LoadMessagesFile(const std::string& path,
                                                         std::vector<Error>* all_errors = nullptr);

// Reads every *.toml of `dir` (in name order) into a catalogue with English. Never fails: a file
// that cannot be read, or a folder that is missing, adds its errors to `errors` (may be null)
// and the catalogue goes on without that language.
MessageCatalogue LoadMessageCatalogue(const std::string& dir, std::vector<Error>* errors);

}  // namespace vt::config
