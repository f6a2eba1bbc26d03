// The schema layer: typed, range-checked reads of one TOML table that record every key they read,
// so that whatever is left unread afterwards is an unknown key (a typo must not silently fall
// back to a default). Every problem becomes a Error with the file, the key's line and a
// reason that starts with the dotted key: "loop.rate_hz: 500 is outside [1, 240]".
//
// Internal to config/: only config/*.cc include this header, because it includes toml++ and the
// public headers keep toml++ out (it is a private dependency of the `config` library).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/result.h"
#include "config/error_log.h"
#include "config/number_range.h"

namespace vt::config {

// A parsed TOML file.
struct TomlDocument {
  toml::table root;
  // The path as the caller gave it: what errors name.
  std::string file;
  // The absolute directory holding the file: what relative paths in it are resolved against.
  std::filesystem::path dir;
};

// Reads and parses `path`. Errors: no such file, not a regular file, larger than 1 MiB, not
// readable (line 0); a character the TOML library cannot take (config/toml_character_check.h);
// a TOML syntax error (the parser's line and description).
Result<TomlDocument> ParseTomlFile(const std::string& path);

// What a path read from a file must be.
enum class PathKind {
  kAny,           // anything, existing or not (an output, or a device that may come later)
  kExistingFile,  // a regular file (or a link to one) that exists now
};

// Reads one table of a TomlDocument. The getters leave their output untouched when the key is
// absent (so it keeps the default it was initialised with) and return false; they write it and
// return true when the value is valid; otherwise they log an error and return false. Every key
// looked up counts as read, valid or not, so a bad value gives one error, not also "unknown key".
class TableReader {
 public:
  // `prefix` is the table's dotted key ("" for the document root, "program.exercise[0]"). The
  // document and the log must outlive the reader. `order_line` (see ErrorLog::Add) is for a file
  // loaded on behalf of another: the line its errors are ordered by; -1 orders them by their own.
  TableReader(const toml::table& table, std::string prefix, const TomlDocument& document,
              ErrorLog* log, int order_line = -1);

  // A number (TOML integer or float) in `range`.
  bool Number(std::string_view key, const Range& range, double* out);
  // A TOML integer (not a float, even 2.0) in [lo, hi]; for Integer, [lo, hi] must fit Int.
  bool Int64(std::string_view key, int64_t lo, int64_t hi, int64_t* out);
  template <typename Int>
  bool Integer(std::string_view key, int64_t lo, int64_t hi, Int* out) {
    int64_t value = 0;
    if (!Int64(key, lo, hi, &value)) return false;
    *out = static_cast<Int>(value);
    return true;
  }
  // A TOML boolean (true or false; 1 and "yes" are errors).
  bool Bool(std::string_view key, bool* out);
  // A string of at most `max_length` bytes without control characters; empty only when
  // `allow_empty`.
  bool String(std::string_view key, std::string* out, bool allow_empty = false,
              size_t max_length = 4096);
  // A string naming one of `choices` (exact spelling); writes the value it stands for.
  template <typename T>
  bool Choice(std::string_view key, std::initializer_list<std::pair<std::string_view, T>> choices,
              T* out) {
    std::string name;
    if (!String(key, &name, true)) return false;
    for (const auto& [choice, value] : choices) {
      if (choice == name) {
        *out = value;
        return true;
      }
    }
    std::string allowed;
    for (const auto& choice : choices) {
      allowed += (allowed.empty() ? "" : ", ") + Quote(choice.first);
    }
    Fail(key, Quote(name) + " is not one of " + allowed);
    return false;
  }
  // A non-empty path; a relative one is resolved against the document's directory. Writes the
  // resolved, lexically normalised path.
  bool Path(std::string_view key, PathKind kind, std::string* out);

  // The sub-table at `key`; nullopt when absent or not a table (logged). An inline table counts.
  std::optional<TableReader> Table(std::string_view key);
  // The tables of the array at `key` (an array of tables or of inline tables), prefixed
  // "key[i]"; empty when absent or not such an array (logged). `present` (may be null) says
  // whether the key was there at all.
  std::vector<TableReader> TableArray(std::string_view key, bool* present = nullptr);
  // The raw value at `key` (marked read), for types the getters do not cover; null when absent.
  const toml::node* Node(std::string_view key);

  // Whether the table holds `key` (does not mark it read).
  bool Has(std::string_view key) const;
  // Marks every key of the table as read: its values cannot be checked (say, the kind that
  // decides what they mean is bad), and one error about that is enough.
  void SkipAll();
  // Logs "prefix.key: required key missing" (at the table's line) when `key` is absent.
  bool Require(std::string_view key);
  // Where a table has kinds whose keys differ (chosen by the key `kind_key`), logs every key
  // that belongs only to a kind other than `kind` and marks it read:
  // "body_source.file: only for kind = "replay" (kind is "simulated")".
  void RejectKeysOfOtherKinds(
      std::string_view kind_key, std::string_view kind,
      std::initializer_list<std::pair<std::string_view, std::initializer_list<std::string_view>>>
          keys_by_kind);

  // Logs an error about `key` at its line (the table's line when absent): "prefix.key: reason".
  void Fail(std::string_view key, const std::string& reason);
  // Logs "unknown key" for every key not read. Call once, after reading the table.
  void Finish();

  // Logs "prefix.key: expected EXPECTED, got a string" (or whatever `node` is).
  void FailWrongType(std::string_view key, const toml::node& node, std::string_view expected);

  // "prefix.key" (or "key" at the root).
  std::string KeyPath(std::string_view key) const;
  // The 1-based line of `key`, or of the table when it is absent (0 for the document root).
  int KeyLine(std::string_view key) const;
  // The table's own line (0 for the document root).
  int TableLine() const;
  // The order line of errors found at `key` (see ErrorLog::Add).
  int OrderLine(std::string_view key) const;
  // The file being read, and the log errors go to (for files loaded on its behalf).
  const TomlDocument& document() const { return *document_; }
  ErrorLog* log() const { return log_; }

  // `text` in double quotes.
  static std::string Quote(std::string_view text);

 private:
  const toml::node* Lookup(std::string_view key);
  void LogAt(int line, std::string reason);

  const toml::table* table_;
  std::string prefix_;
  const TomlDocument* document_;
  ErrorLog* log_;
  int order_line_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace vt::config
