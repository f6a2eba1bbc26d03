// The errors one configuration load found, across every file it read (the main file, and the
// patient profiles and exercise entries it names), kept in the order an operator fixes them in.
// Internal to config/; the public loaders return its first error and may hand out all of them.
#pragma once

#include <utility>
#include <vector>

#include "base/result.h"

namespace vt::config {

class ErrorLog {
 public:
  // Records `error`. `order_line` is the line of the main file it was found from: error.line
  // itself for an error in the main file, the referencing key's line for one in a file it names.
  void Add(Error error, int order_line);
  // Records every error of a file loaded on behalf of the main file at `order_line`.
  void AddAll(const std::vector<Error>& errors, int order_line);

  bool empty() const { return errors_.empty(); }
  // Every error, sorted by order line; errors with the same order line keep the order found.
  std::vector<Error> Sorted() const;

  // `value` when no error was recorded, else the first of Sorted(). Either way, `all_errors`
  // (may be null) receives Sorted().
  template <typename T>
  Result<T> Conclude(T value, std::vector<Error>* all_errors) const {
    std::vector<Error> sorted = Sorted();
    if (all_errors != nullptr) *all_errors = sorted;
    if (sorted.empty()) return value;
    return sorted.front();
  }

 private:
  struct Entry {
    int order_line = 0;
    Error error;
  };
  std::vector<Entry> errors_;
};

}  // namespace vt::config
