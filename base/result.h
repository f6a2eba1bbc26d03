// Result<T>: a value or an Error naming the file, line and reason; Status: success or an Error.
//
// Parsers, builders and device calls return Result or Status instead of throwing, so the daemon's
// loop can keep running on what it had when an outside file is bad (STYLE.md, "Errors").
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace vt {

// Why an operation failed. `line` is 1-based and 0 when the error is not tied to a line.
struct Error {
  std::string file;
  int line = 0;
  std::string reason;

  // "file:line: reason", "file: reason" or "reason", whichever parts are known.
  std::string Message() const {
    std::string out;
    if (!file.empty()) {
      out += file;
      if (line > 0) out += ":" + std::to_string(line);
      out += ": ";
    }
    return out + reason;
  }
};

// Holds either a T or an Error. Accessing the wrong alternative is a programming error
// (std::bad_variant_access).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<T>(state_); }
  const T& value() const& { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<Error>(state_); }

 private:
  std::variant<T, Error> state_;
};

// The outcome of an operation that returns nothing: success (`return {};`) or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error)
      : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }

  // Only for a failed Status (a programming error otherwise, as for Result).
  const Error& error() const {
    if (ok_) throw std::bad_variant_access();
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace vt
