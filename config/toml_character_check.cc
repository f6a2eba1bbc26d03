#include "config/toml_character_check.h"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace vt::config {
namespace {

bool IsAscii(char c) { return static_cast<unsigned char>(c) < 0x80; }

bool IsSpace(char c) { return c == ' ' || c == '\t'; }

// What ends a bare value (a number, date, boolean) for toml++: it reads every character up to
// one of these, and asks each whether it is whitespace.
bool EndsBareValue(char c) { return IsSpace(c) || c == ']' || c == '}' || c == ',' || c == '#'; }

// What toml++ skips after a line-ending backslash: spaces, tabs and line breaks.
bool IsSkippedAfterLineEndingBackslash(char c) { return IsSpace(c) || c == '\r' || c == '\n'; }

// Which text region the scan is in: strings and comments may hold any UTF-8.
enum class Region { kBare, kComment, kBasic, kLiteral, kMultiLineBasic, kMultiLineLiteral };

// Outside strings and comments, what comes next in the grammar. Only a quote where a key or a
// value starts opens a string: elsewhere toml++ may read through it (a number is read to its
// end before it is refused), so its characters are checked as bare ones.
enum class Expect {
  kKey,         // a key or a table header (a line's start, after '{' or ',' in an inline table)
  kValue,       // a value (after '=', after '[' or ',' in an array)
  kBareValue,   // inside a number, date or boolean
  kAfterValue,  // after a value or a header: only ',', a closing bracket, a comment or the end
};

// What encloses the scan outside strings.
enum class Container { kArray, kInlineTable, kHeader };

class CharacterScan {
 public:
  CharacterScan(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::optional<Error> Run() {
    if (text_.starts_with("\xEF\xBB\xBF")) at_ = 3;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        LineBreak();
        continue;
      }
      if (auto error = Step(c)) return error;
    }
    return std::nullopt;
  }

 private:
  void LineBreak() {
    ++line_;
    ++at_;
    if (region_ == Region::kMultiLineBasic || region_ == Region::kMultiLineLiteral) return;
    // A line break ends a comment; it ends a one-line string too, as an error toml++ reports
    // there (reading nothing after it).
    region_ = Region::kBare;
    if (containers_.empty() || containers_.back() == Container::kHeader) {
      containers_.clear();
      expect_ = Expect::kKey;
    } else if (expect_ == Expect::kBareValue) {
      expect_ = Expect::kAfterValue;
    }
  }

  // Reads the character at `at_` in the current region and moves past it (and what it implies).
  std::optional<Error> Step(char c) {
    if (region_ != Region::kBare) {
      // In a comment or string only a few characters matter: skip to the next one. Run() reads
      // the line breaks.
      at_ = std::min(text_.find_first_of(Stops(region_), at_), text_.size());
      if (at_ == text_.size() || text_[at_] == '\n') return std::nullopt;
      c = text_[at_];
    }
    switch (region_) {
      case Region::kBare:
        if (!IsAscii(c)) {
          return Refuse(
              "a non-ASCII character outside a string or comment (TOML allows them only "
              "inside quotes or after #)");
        }
        Bare(c);
        return std::nullopt;
      case Region::kComment:
        break;
      case Region::kBasic:
        // An escaped character never ends the string; a line break after the backslash is left
        // to Run() so the line count stays right.
        if (c == '\\' && at_ + 1 < text_.size() && text_[at_ + 1] != '\n') {
          ++at_;
        } else if (c == '"') {
          EndString();
        }
        break;
      case Region::kLiteral:
        if (c == '\'') EndString();
        break;
      case Region::kMultiLineBasic:
        if (c == '\\') return Escape();
        if (OpensTriple('"')) return CloseMultiLine('"');
        break;
      case Region::kMultiLineLiteral:
        if (OpensTriple('\'')) return CloseMultiLine('\'');
        break;
    }
    ++at_;
    return std::nullopt;
  }

  // The characters that end or escape something in `region` (a string or a comment).
  static std::string_view Stops(Region region) {
    switch (region) {
      case Region::kBasic:
      case Region::kMultiLineBasic:
        return "\"\\\n";
      case Region::kLiteral:
      case Region::kMultiLineLiteral:
        return "'\n";
      case Region::kComment:
      case Region::kBare:
        break;
    }
    return "\n";
  }

  // One ASCII character outside strings and comments.
  void Bare(char c) {
    if (expect_ == Expect::kBareValue && !EndsBareValue(c)) {
      ++at_;  // quotes included: toml++ reads them as part of the value
      return;
    }
    if (expect_ == Expect::kBareValue) expect_ = Expect::kAfterValue;
    if (IsSpace(c)) {
      ++at_;
      return;
    }
    if (c == '#') {
      region_ = Region::kComment;
      ++at_;
      return;
    }
    if ((c == '"' || c == '\'') && (expect_ == Expect::kKey || expect_ == Expect::kValue)) {
      OpenString(c);
      return;
    }
    switch (expect_) {
      case Expect::kKey:
        if (c == '=') {
          expect_ = Expect::kValue;
        } else if (c == '[' && containers_.empty()) {
          containers_.push_back(Container::kHeader);
          if (at_ + 1 < text_.size() && text_[at_ + 1] == '[') ++at_;
        } else if (c == ']' || c == '}') {
          CloseBracket(c);
        }
        break;
      case Expect::kValue:
        if (c == '[') {
          containers_.push_back(Container::kArray);
        } else if (c == '{') {
          containers_.push_back(Container::kInlineTable);
          expect_ = Expect::kKey;
        } else if (c == ']' || c == '}') {
          CloseBracket(c);  // an empty array or inline table (or a trailing comma)
        } else if (c != ',') {
          expect_ = Expect::kBareValue;
        }
        break;
      case Expect::kAfterValue:
        if (c == ',' && !containers_.empty()) {
          expect_ = containers_.back() == Container::kArray ? Expect::kValue : Expect::kKey;
        } else if (c == ']' || c == '}') {
          CloseBracket(c);
        }
        break;
      case Expect::kBareValue:
        break;
    }
    ++at_;
  }

  // A closing bracket `c` ends what it closes; a stray one is left to toml++ to refuse.
  void CloseBracket(char c) {
    if (containers_.empty()) return;
    const Container open = containers_.back();
    const bool closes = (c == ']' && (open == Container::kArray || open == Container::kHeader)) ||
                        (c == '}' && open == Container::kInlineTable);
    if (!closes) return;
    containers_.pop_back();
    expect_ = Expect::kAfterValue;
    // "]]" ends an array-of-tables header.
    if (open == Container::kHeader && at_ + 1 < text_.size() && text_[at_ + 1] == ']') ++at_;
  }

  void OpenString(char quote) {
    string_is_key_ = expect_ == Expect::kKey;
    if (OpensTriple(quote)) {
      region_ = quote == '"' ? Region::kMultiLineBasic : Region::kMultiLineLiteral;
      at_ += 3;
    } else {
      region_ = quote == '"' ? Region::kBasic : Region::kLiteral;
      ++at_;
    }
  }

  // After the closing quote: a key's part is followed by '.', '=' or ']'; a value by the rest.
  void EndString() {
    region_ = Region::kBare;
    expect_ = string_is_key_ ? Expect::kKey : Expect::kAfterValue;
  }

  // A backslash in a multi-line basic string: toml++ classifies the next character as
  // whitespace or not, and after a line-ending backslash the first character it does not skip.
  std::optional<Error> Escape() {
    std::size_t next = at_ + 1;
    if (next < text_.size() && !IsAscii(text_[next])) {
      return Refuse(
          "a backslash before a non-ASCII character in a multi-line string (not a TOML "
          "escape; write the character without the backslash)");
    }
    if (next < text_.size() && IsSkippedAfterLineEndingBackslash(text_[next])) {
      while (next < text_.size() && IsSkippedAfterLineEndingBackslash(text_[next])) {
        if (text_[next] == '\n') ++line_;
        ++next;
      }
      if (next < text_.size() && !IsAscii(text_[next])) {
        return Refuse(
            "a non-ASCII character right after a line-ending backslash in a multi-line "
            "string, which the TOML library here misreads; put it on the line before "
            "the backslash or write it as \\uXXXX");
      }
      at_ = next;
      return std::nullopt;
    }
    at_ = next + 1;  // an ordinary escape: \" does not end the string
    return std::nullopt;
  }

  // The closing delimiter of a multi-line string, with the up to two quotes before it that TOML
  // counts as content ("""a"""" holds a").
  std::optional<Error> CloseMultiLine(char quote) {
    at_ += 3;
    for (int extra = 0; extra < 2 && at_ < text_.size() && text_[at_] == quote; ++extra) {
      ++at_;
    }
    EndString();
    return std::nullopt;
  }

  // Whether three `quote`s start at `at_`: the delimiter of a multi-line string.
  bool OpensTriple(char quote) const {
    return at_ + 2 < text_.size() && text_[at_] == quote && text_[at_ + 1] == quote &&
           text_[at_ + 2] == quote;
  }

  Error Refuse(std::string reason) const { return Error{file_, line_, std::move(reason)}; }

  std::string_view text_;
  const std::string& file_;
  std::size_t at_ = 0;
  int line_ = 1;
  Region region_ = Region::kBare;
  Expect expect_ = Expect::kKey;
  std::vector<Container> containers_;
  // Whether the string being read is a key's part (a quoted key) rather than a value.
  bool string_is_key_ = false;
};

}  // namespace

std::optional<Error> CheckTomlCharacters(std::string_view text, const std::string& file) {
  return CharacterScan(text, file).Run();
}

}  // namespace vt::config
