#include "config/error_log.h"

#include <algorithm>
#include <utility>

namespace vt::config {

void ErrorLog::Add(Error error, int order_line) {
  errors_.push_back({order_line, std::move(error)});
}

void ErrorLog::AddAll(const std::vector<Error>& errors, int order_line) {
  for (const Error& error : errors) Add(error, order_line);
}

std::vector<Error> ErrorLog::Sorted() const {
  std::vector<Entry> entries = errors_;
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.order_line < b.order_line; });
  std::vector<Error> out;
  out.reserve(entries.size());
  for (Entry& entry : entries) out.push_back(std::move(entry.error));
  return out;
}

}  // namespace vt::config
