// Intervals of allowed numbers and how errors print numbers: the part of the schema layer that
// needs no TOML (config/toml_reader.h uses it).
#pragma once

#include <string>

namespace vt::config {

// An interval of allowed numbers; each end is open or closed and may be infinite. Non-finite
// values (TOML's inf and nan) are never allowed, whatever the interval.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;

  // [lo, hi]
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  // (lo, hi]
  static Range OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
  // [lo, +inf)
  static Range AtLeast(double lo);

  bool Contains(double value) const;
  // "(0, 1]", "[0, inf)".
  std::string ToString() const;
};

// The shortest text that reads back as `value` ("0.1", "240", "1e+09").
std::string FormatNumber(double value);

}  // namespace vt::config
