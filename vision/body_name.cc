// Body names (body_name.h).
#include "vision/body_name.h"

#include <array>
#include <charconv>
#include <utility>

namespace vt::vision {

namespace {

// A variant name: [a-z][a-z0-9_]*, so that a name can never reach outside the bodies' folder.
std::string CheckVariantName(std::string_view name) {
  if (name.empty()) return "empty body name";
  if (name.front() < 'a' || name.front() > 'z') {
    return "body name '" + std::string(name) + "' must start with a lowercase letter";
  }
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
      return "body name '" + std::string(name) +
             "' may only hold lowercase letters, digits and '_'";
    }
  }
  return {};
}

}  // namespace

Result<BodyBlendName> ParseBodyName(std::string_view text) {
  const auto fail = [](std::string why) { return Error{"", 0, std::move(why)}; };
  const size_t plus = text.find('+');
  if (plus == std::string_view::npos) {
    if (text.find('@') != std::string_view::npos) {
      return fail("blend '" + std::string(text) + "' must be 'A+B@W'");
    }
    if (std::string reason = CheckVariantName(text); !reason.empty()) return fail(reason);
    return BodyBlendName{std::string(text), {}, 0.0};
  }
  const size_t at = text.find('@', plus);
  if (at == std::string_view::npos || text.find('+', plus + 1) != std::string_view::npos ||
      text.find('@', at + 1) != std::string_view::npos) {
    return fail("blend '" + std::string(text) + "' must be 'A+B@W'");
  }
  const std::string_view first = text.substr(0, plus);
  const std::string_view second = text.substr(plus + 1, at - plus - 1);
  const std::string_view weight_text = text.substr(at + 1);
  if (std::string reason = CheckVariantName(first); !reason.empty())
    return fail("blend: " + reason);
  if (std::string reason = CheckVariantName(second); !reason.empty()) {
    return fail("blend: " + reason);
  }
  if (first == second) return fail("blend of '" + std::string(first) + "' with itself");
  // digits[.digits] only (no sign, exponent or locale), then the value by std::from_chars
  // (correctly rounded, however many digits FormatBodyName wrote).
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  size_t i = 0;
  while (i < weight_text.size() && digit(weight_text[i])) ++i;
  bool plain = i > 0;
  if (plain && i < weight_text.size()) {
    plain = weight_text[i] == '.' && i + 1 < weight_text.size();
    for (size_t k = i + 1; plain && k < weight_text.size(); ++k) plain = digit(weight_text[k]);
  }
  if (!plain) {
    return fail("blend weight '" + std::string(weight_text) +
                "' is not a decimal number like 0.25");
  }
  double weight = 0.0;
  const char* end = weight_text.data() + weight_text.size();
  const auto [ptr, ec] = std::from_chars(weight_text.data(), end, weight);
  if (ec != std::errc() || ptr != end || !(weight >= 0.0 && weight <= 1.0)) {
    return fail("blend weight '" + std::string(weight_text) + "' is not in [0, 1]");
  }
  return BodyBlendName{std::string(first), std::string(second), weight};
}

std::string FormatBodyName(const BodyBlendName& name) {
  if (!name.is_blend()) return name.a;
  // Fixed notation, the shortest digits that read back to the same double (no exponent, which
  // the parser refuses); a weight in [0, 1] needs at most ~1100 characters.
  std::array<char, 1200> buffer;
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), name.weight_b,
                                       std::chars_format::fixed);
  const std::string weight = ec == std::errc() ? std::string(buffer.data(), ptr) : "0";
  return name.a + "+" + name.b + "@" + weight;
}

}  // namespace vt::vision
