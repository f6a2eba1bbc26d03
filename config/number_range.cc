#include "config/number_range.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace vt::config {

Range Range::AtLeast(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, true};
}

bool Range::Contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above_lo = lo_open ? value > lo : value >= lo;
  const bool below_hi = hi_open ? value < hi : value <= hi;
  return above_lo && below_hi;
}

std::string Range::ToString() const {
  return std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace vt::config
