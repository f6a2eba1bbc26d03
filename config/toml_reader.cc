#include "config/toml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "config/toml_character_check.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;

// The largest file read: far above any real configuration, profile or library entry (a few
// kilobytes), low enough that a wrong path (a log, a recording) fails fast.
constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

// "a string", "an integer": how errors name what a file holds.
std::string_view TypeName(toml::node_type type) {
  switch (type) {
    case toml::node_type::none:
      return "nothing";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
  }
  return "an unknown type";
}

int LineOf(const toml::source_region& region) { return static_cast<int>(region.begin.line); }

}  // namespace

Result<TomlDocument> ParseTomlFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return Error{path, 0, "no such file"};
  if (fs::is_directory(status)) return Error{path, 0, "is a directory, not a file"};
  // Not a device or a pipe: reading one could block start-up or never end.
  if (!fs::is_regular_file(status)) return Error{path, 0, "is not a regular file"};
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    return Error{path, 0,
                 "is " + std::to_string(size) + " bytes, more than a configuration file's " +
                     std::to_string(kMaxFileBytes)};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path, 0, std::string("cannot read: ") + std::strerror(errno)};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{path, 0, "cannot read: input error"};

  if (auto refused = CheckTomlCharacters(text, path)) return *refused;
  TomlDocument document;
  try {
    document.root = toml::parse(std::string_view(text), std::string_view(path));
  } catch (const toml::parse_error& error) {
    return Error{path, LineOf(error.source()), std::string(error.description())};
  }
  document.file = path;
  fs::path absolute = fs::absolute(fs::path(path), ec);
  if (ec) absolute = fs::path(path);
  document.dir = absolute.lexically_normal().parent_path();
  return document;
}

TableReader::TableReader(const toml::table& table, std::string prefix, const TomlDocument& document,
                         ErrorLog* log, int order_line)
    : table_(&table),
      prefix_(std::move(prefix)),
      document_(&document),
      log_(log),
      order_line_(order_line) {}

const toml::node* TableReader::Lookup(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node != nullptr) read_.emplace(key);
  return node;
}

const toml::node* TableReader::Node(std::string_view key) { return Lookup(key); }

bool TableReader::Has(std::string_view key) const { return table_->contains(key); }

bool TableReader::Number(std::string_view key, const Range& range, double* out) {
  const toml::node* node = Lookup(key);
  if (node == nullptr) return false;
  double value = 0.0;
  if (const auto* integer = node->as_integer()) {
    value = static_cast<double>(integer->get());
  } else if (const auto* floating = node->as_floating_point()) {
    value = floating->get();
  } else {
    FailWrongType(key, *node, "a number");
    return false;
  }
  if (!std::isfinite(value)) {
    Fail(key, FormatNumber(value) + " is not a finite number");
    return false;
  }
  if (!range.Contains(value)) {
    Fail(key, FormatNumber(value) + " is outside " + range.ToString());
    return false;
  }
  *out = value;
  return true;
}

bool TableReader::Int64(std::string_view key, int64_t lo, int64_t hi, int64_t* out) {
  const toml::node* node = Lookup(key);
  if (node == nullptr) return false;
  const auto* integer = node->as_integer();
  if (integer == nullptr) {
    FailWrongType(key, *node, "an integer");
    return false;
  }
  const int64_t value = integer->get();
  if (value < lo || value > hi) {
    Fail(key, std::to_string(value) + " is outside [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
    return false;
  }
  *out = value;
  return true;
}

bool TableReader::Bool(std::string_view key, bool* out) {
  const toml::node* node = Lookup(key);
  if (node == nullptr) return false;
  const auto* boolean = node->as_boolean();
  if (boolean == nullptr) {
    FailWrongType(key, *node, "a boolean");
    return false;
  }
  *out = boolean->get();
  return true;
}

bool TableReader::String(std::string_view key, std::string* out, bool allow_empty,
                         size_t max_length) {
  const toml::node* node = Lookup(key);
  if (node == nullptr) return false;
  const auto* string = node->as_string();
  if (string == nullptr) {
    FailWrongType(key, *node, "a string");
    return false;
  }
  const std::string& value = string->get();
  if (value.empty() && !allow_empty) {
    Fail(key, "must not be empty");
    return false;
  }
  if (value.size() > max_length) {
    Fail(key, "is " + std::to_string(value.size()) + " bytes long, more than " +
                  std::to_string(max_length));
    return false;
  }
  for (const char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      Fail(key, "contains a control character");
      return false;
    }
  }
  *out = value;
  return true;
}

bool TableReader::Path(std::string_view key, PathKind kind, std::string* out) {
  std::string text;
  if (!String(key, &text)) return false;
  fs::path path(text);
  if (path.is_relative()) path = document_->dir / path;
  path = path.lexically_normal();
  if (kind == PathKind::kExistingFile) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
      Fail(key, Quote(path.string()) + " does not exist");
      return false;
    }
    if (!fs::is_regular_file(status)) {
      Fail(key, Quote(path.string()) + " is not a regular file");
      return false;
    }
  }
  *out = path.string();
  return true;
}

std::optional<TableReader> TableReader::Table(std::string_view key) {
  const toml::node* node = Lookup(key);
  if (node == nullptr) return std::nullopt;
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    FailWrongType(key, *node, "a table");
    return std::nullopt;
  }
  return TableReader(*table, KeyPath(key), *document_, log_, order_line_);
}

std::vector<TableReader> TableReader::TableArray(std::string_view key, bool* present) {
  std::vector<TableReader> out;
  const toml::node* node = Lookup(key);
  if (present != nullptr) *present = node != nullptr;
  if (node == nullptr) return out;
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    FailWrongType(key, *node, "an array of tables");
    return out;
  }
  for (size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const std::string element_path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (const toml::table* table = element.as_table()) {
      out.emplace_back(*table, element_path, *document_, log_, order_line_);
    } else {
      LogAt(LineOf(element.source()),
            element_path + ": expected a table, got " + std::string(TypeName(element.type())));
    }
  }
  return out;
}

void TableReader::SkipAll() {
  for (const auto& [key, node] : *table_) read_.emplace(key.str());
}

bool TableReader::Require(std::string_view key) {
  if (Has(key)) return true;
  LogAt(TableLine(), KeyPath(key) + ": required key missing");
  return false;
}

void TableReader::RejectKeysOfOtherKinds(
    std::string_view kind_key, std::string_view kind,
    std::initializer_list<std::pair<std::string_view, std::initializer_list<std::string_view>>>
        keys_by_kind) {
  std::set<std::string_view> own;
  for (const auto& [name, keys] : keys_by_kind) {
    if (name == kind) own.insert(keys.begin(), keys.end());
  }
  for (const auto& [name, keys] : keys_by_kind) {
    if (name == kind) continue;
    for (const std::string_view key : keys) {
      if (own.contains(key) || !Has(key) || read_.contains(key)) continue;
      read_.emplace(key);
      Fail(key, "only for " + std::string(kind_key) + " = " + Quote(name) + " (" +
                    std::string(kind_key) + " is " + Quote(kind) + ")");
    }
  }
}

void TableReader::Fail(std::string_view key, const std::string& reason) {
  LogAt(KeyLine(key), KeyPath(key) + ": " + reason);
}

void TableReader::Finish() {
  for (const auto& [key, node] : *table_) {
    if (read_.contains(key.str())) continue;
    LogAt(LineOf(key.source()), KeyPath(key.str()) + ": unknown key");
  }
}

std::string TableReader::KeyPath(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

int TableReader::KeyLine(std::string_view key) const {
  const auto it = table_->find(key);
  if (it == table_->end()) return TableLine();
  return LineOf(it->first.source());
}

int TableReader::TableLine() const { return prefix_.empty() ? 0 : LineOf(table_->source()); }

int TableReader::OrderLine(std::string_view key) const {
  return order_line_ >= 0 ? order_line_ : KeyLine(key);
}

std::string TableReader::Quote(std::string_view text) { return "\"" + std::string(text) + "\""; }

void TableReader::LogAt(int line, std::string reason) {
  log_->Add(Error{document_->file, line, std::move(reason)}, order_line_ >= 0 ? order_line_ : line);
}

void TableReader::FailWrongType(std::string_view key, const toml::node& node,
                                std::string_view expected) {
  Fail(key, "expected " + std::string(expected) + ", got " + std::string(TypeName(node.type())));
}

}  // namespace vt::config
