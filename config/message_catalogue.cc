#include "config/message_catalogue.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <system_error>
#include <utility>
#include <variant>

#include "config/error_log.h"
#include "config/language_code.h"
#include "config/toml_reader.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;

// Longest text: two lines on the kiosk, or a spoken sentence.
constexpr size_t kMaxMessageBytes = 400;

bool IsPlaceholderChar(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }

std::string JoinPlaceholders(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "{" : ", {") + name + "}";
  return out;
}

// `text` with each "{name}" of `args` replaced by its value; a message value is `messages`'s
// text of that message.
std::string FillPlaceholders(const Messages& messages, std::string_view text,
                             std::span<const MessageArg> args) {
  std::string out;
  out.reserve(text.size() + 16);
  for (size_t i = 0; i < text.size(); ++i) {
    const size_t close = text[i] == '{' ? text.find('}', i) : std::string_view::npos;
    if (close != std::string_view::npos) {
      const std::string_view name = text.substr(i + 1, close - i - 1);
      const auto arg = std::find_if(args.begin(), args.end(),
                                    [&](const MessageArg& a) { return a.name == name; });
      if (arg != args.end()) {
        if (const MessageId* message = std::get_if<MessageId>(&arg->value)) {
          out += messages.Text(*message);
        } else {
          out += std::get<std::string>(arg->value);
        }
        i = close;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

}  // namespace

Messages::Messages(std::string language, std::array<std::string, kMessageCount> texts)
    : language_(std::move(language)), texts_(std::move(texts)) {}

std::shared_ptr<const Messages> Messages::English() {
  static const std::shared_ptr<const Messages> english = [] {
    std::array<std::string, kMessageCount> texts;
    for (int i = 0; i < kMessageCount; ++i) {
      texts[i] = std::string(EnglishMessage(static_cast<MessageId>(i)));
    }
    return std::make_shared<const Messages>("en", std::move(texts));
  }();
  return english;
}

std::string Messages::Format(MessageId id, std::initializer_list<MessageArg> args) const {
  return FillPlaceholders(*this, Text(id), std::span<const MessageArg>(args.begin(), args.size()));
}

std::string Messages::Format(const MessageText& text) const {
  if (!text.id) return text.verbatim;
  return FillPlaceholders(*this, Text(*text.id), text.args);
}

std::string_view Messages::Phrase(motion::FeedbackPhrase phrase) const {
  const std::optional<MessageId> id = MessageOf(phrase);
  return id ? Text(*id) : std::string_view();
}

std::string Messages::ScoreText(motion::FeedbackPhrase band, motion::FeedbackPhrase advice) const {
  std::string text(Phrase(band));
  if (!text.empty()) text += ' ';
  text += Phrase(advice);
  if (motion::IsReminder(advice)) text += '.';  // reminders are written without a full stop
  return text;
}

std::string WholeNumber(double value) {
  char text[400];  // room for any double: a %.0f of one is at most 309 digits
  std::snprintf(text, sizeof text, "%.0f", value);
  return text;
}

Result<std::vector<std::string>> MessagePlaceholders(std::string_view text) {
  std::vector<std::string> names;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '}') return Error{"", 0, "a '}' that closes no placeholder"};
    if (text[i] != '{') continue;
    size_t end = i + 1;
    while (end < text.size() && IsPlaceholderChar(text[end])) ++end;
    if (end == i + 1 || end >= text.size() || text[end] != '}') {
      return Error{"", 0, "a '{' that opens no placeholder like {count}"};
    }
    names.emplace_back(text.substr(i + 1, end - i - 1));
    i = end;
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

MessageCatalogue::MessageCatalogue() { Add(Messages::English()); }

void MessageCatalogue::Add(std::shared_ptr<const Messages> messages) {
  std::string language = messages->language();
  by_language_[std::move(language)] = std::move(messages);
}

std::shared_ptr<const Messages> MessageCatalogue::Find(std::string_view language) const {
  if (auto it = by_language_.find(language); it != by_language_.end()) return it->second;
  if (auto it = by_language_.find(PrimaryLanguage(language)); it != by_language_.end()) {
    return it->second;
  }
  return nullptr;
}

std::shared_ptr<const Messages> MessageCatalogue::ForLanguage(std::string_view language) const {
  std::shared_ptr<const Messages> found = Find(language);
  return found ? found : by_language_.at("en");
}

std::vector<std::string> MessageCatalogue::languages() const {
  std::vector<std::string> out;
  for (const auto& [language, messages] : by_language_) out.push_back(language);
  return out;
}

Result<std::shared_ptr<const Messages>> LoadMessagesFile(const std::string& path,
                                                         std::vector<Error>* all_errors) {
  ErrorLog log;
  const std::string language = fs::path(path).stem().string();
  std::shared_ptr<const Messages> none;
  if (!IsLanguageCode(language)) {
    log.Add(
        Error{path, 0, "the file's name is not a language code like \"de.toml\" or \"de-ch.toml\""},
        0);
    return log.Conclude(none, all_errors);
  }
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(none, all_errors);
  }
  TableReader root(document->root, "", *document, &log);
  std::array<std::string, kMessageCount> texts;
  for (int i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    const std::string_view key = MessageKey(id);
    if (!root.Require(key) || !root.String(key, &texts[i], false, kMaxMessageBytes)) continue;
    Result<std::vector<std::string>> names = MessagePlaceholders(texts[i]);
    if (!names) {
      root.Fail(key, names.error().reason);
      continue;
    }
    const std::vector<std::string> english = *MessagePlaceholders(EnglishMessage(id));
    if (*names != english) {
      root.Fail(key, "has placeholders " + JoinPlaceholders(*names) + ", English has " +
                         JoinPlaceholders(english));
    }
  }
  root.Finish();
  if (!log.empty()) return log.Conclude(none, all_errors);
  return log.Conclude(std::make_shared<const Messages>(language, std::move(texts)), all_errors);
}

MessageCatalogue LoadMessageCatalogue(const std::string& dir, std::vector<Error>* errors) {
  MessageCatalogue catalogue;
  std::error_code ec;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".toml") files.push_back(it->path());
  }
  if (ec) {
    if (errors != nullptr) {
      errors->push_back(Error{dir, 0, "cannot read the message catalogue folder: " + ec.message()});
    }
    return catalogue;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    std::vector<Error> file_errors;
    Result<std::shared_ptr<const Messages>> messages =
        LoadMessagesFile(file.string(), &file_errors);
    if (messages) {
      catalogue.Add(std::move(*messages));
    } else if (errors != nullptr) {
      errors->insert(errors->end(), file_errors.begin(), file_errors.end());
    }
  }
  return catalogue;
}

}  // namespace vt::config
