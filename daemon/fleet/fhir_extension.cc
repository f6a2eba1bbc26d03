#include "daemon/fleet/fhir_extension.h"

#include <cmath>
#include <limits>

namespace vt::daemon::fleet {
namespace {

using nlohmann::json;

// The value of `part` in `extension`, whatever its value[x] key, or null.
const json* PartValue(const json* extension, std::string_view part) {
  if (extension == nullptr || !extension->is_object()) return nullptr;
  const auto parts = extension->find("extension");
  if (parts == extension->end() || !parts->is_array()) return nullptr;
  for (const json& entry : *parts) {
    if (!entry.is_object() || entry.value("url", "") != part) continue;
    for (auto field = entry.begin(); field != entry.end(); ++field) {
      if (field.key().starts_with("value")) return &field.value();
    }
  }
  return nullptr;
}

}  // namespace

const json* QuantityValue(const json& quantity) {
  if (!quantity.is_object()) return nullptr;
  const auto value = quantity.find("value");
  return value == quantity.end() || !value->is_number() ? nullptr : &*value;
}

ComplexExtension::ComplexExtension(std::string_view url)
    : extension_({{"url", std::string(url)}, {"extension", json::array()}}) {}

ComplexExtension& ComplexExtension::String(std::string_view part, std::string_view text) {
  if (!text.empty()) {
    extension_["extension"].push_back({{"url", std::string(part)}, {"valueString", text}});
  }
  return *this;
}

ComplexExtension& ComplexExtension::Code(std::string_view part, std::string_view code) {
  if (!code.empty()) {
    extension_["extension"].push_back({{"url", std::string(part)}, {"valueCode", code}});
  }
  return *this;
}

ComplexExtension& ComplexExtension::Decimal(std::string_view part, double value) {
  if (std::isfinite(value)) {
    extension_["extension"].push_back({{"url", std::string(part)}, {"valueDecimal", value}});
  }
  return *this;
}

ComplexExtension& ComplexExtension::Integer(std::string_view part, int64_t value) {
  extension_["extension"].push_back({{"url", std::string(part)}, {"valueInteger", value}});
  return *this;
}

const json* FindExtension(const json& element, std::string_view url) {
  if (!element.is_object()) return nullptr;
  const auto extensions = element.find("extension");
  if (extensions == element.end() || !extensions->is_array()) return nullptr;
  for (const json& extension : *extensions) {
    if (extension.is_object() && extension.value("url", "") == url) return &extension;
  }
  return nullptr;
}

std::string PartString(const json* extension, std::string_view part) {
  const json* value = PartValue(extension, part);
  return value != nullptr && value->is_string() ? value->get<std::string>() : std::string();
}

double PartDecimal(const json* extension, std::string_view part) {
  const json* value = PartValue(extension, part);
  if (value != nullptr && value->is_object()) value = QuantityValue(*value);
  return value != nullptr && value->is_number() ? value->get<double>()
                                                : std::numeric_limits<double>::quiet_NaN();
}

int64_t PartInteger(const json* extension, std::string_view part, int64_t absent) {
  const json* value = PartValue(extension, part);
  return value != nullptr && value->is_number_integer() ? value->get<int64_t>() : absent;
}

}  // namespace vt::daemon::fleet
