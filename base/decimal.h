// Fast, exact parsing of plain decimal numbers, shared by the text formats' readers.
#pragma once

#include <array>
#include <cstdint>

namespace vt {

// 10^0 .. 10^22: every one is exactly representable as a double.
inline constexpr std::array<double, 23> kExactPowersOfTen = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Parses `[-]digits[.digits]` with at least one integer digit and at most 15 digits in all at
// [p, end), stopping at the first character that cannot continue it, and returns the pointer
// there; returns nullptr (and leaves *value alone) for anything else, which the caller then
// hands to std::from_chars. The digits as an integer m < 10^15 < 2^53 and 10^k are exact
// doubles, so m / 10^k is the correctly rounded value, the double std::from_chars would give
// (Clinger's fast path), several times faster.
inline const char* ParsePlainDecimal(const char* p, const char* end, double* value) {
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  uint64_t mantissa = 0;
  const char* const integer_begin = p;
  while (p != end && static_cast<unsigned>(*p - '0') < 10u) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  const long integer_digits = p - integer_begin;
  long fraction_digits = 0;
  if (integer_digits > 0 && p != end && *p == '.') {
    const char* const fraction_begin = ++p;
    while (p != end && static_cast<unsigned>(*p - '0') < 10u) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      ++p;
    }
    fraction_digits = p - fraction_begin;
    if (fraction_digits == 0) return nullptr;  // "1." is left to from_chars
  }
  if (integer_digits == 0 || integer_digits + fraction_digits > 15) return nullptr;
  const double magnitude = static_cast<double>(mantissa) / kExactPowersOfTen[fraction_digits];
  *value = negative ? -magnitude : magnitude;
  return p;
}

}  // namespace vt
