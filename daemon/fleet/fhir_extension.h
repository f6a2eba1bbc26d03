// FHIR R4's extension element in JSON, written and read in one place: a complex extension is
// {"url": ..., "extension": [{"url": "<part>", "value<Type>": ...}, ...]}. The fleet's resources
// carry the unit's records in such extensions (fhir_resources.h), and the clinic's report reads
// them back (fhir_records.h).
//
// FHIR has no empty string and no NaN: a part whose text is empty or whose number is not finite
// is left out, and reads back as the empty text or NaN.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace vt::daemon::fleet {

// Builds one complex extension, part by part, in the order they are added.
class ComplexExtension {
 public:
  explicit ComplexExtension(std::string_view url);

  // valueString; left out when `text` is empty.
  ComplexExtension& String(std::string_view part, std::string_view text);
  // valueCode; left out when `code` is empty.
  ComplexExtension& Code(std::string_view part, std::string_view code);
  // valueDecimal; left out when `value` is NaN or infinite.
  ComplexExtension& Decimal(std::string_view part, double value);
  // valueInteger (FHIR's is 32-bit; the store's row ids and positions stay far below).
  ComplexExtension& Integer(std::string_view part, int64_t value);

  const nlohmann::json& json() const { return extension_; }

 private:
  nlohmann::json extension_;
};

// The number of a FHIR Quantity ({"value": ..., "unit": ...}), or null.
const nlohmann::json* QuantityValue(const nlohmann::json& quantity);

// The first extension of `element` (a resource, a component, a note) with `url`, or null.
const nlohmann::json* FindExtension(const nlohmann::json& element, std::string_view url);

// A part of the complex extension `extension` (may be null): its text ("" when absent), its
// number (valueDecimal, or valueQuantity's value; NaN when absent), its integer (valueInteger or
// valuePositiveInt; `absent` when absent).
std::string PartString(const nlohmann::json* extension, std::string_view part);
double PartDecimal(const nlohmann::json* extension, std::string_view part);
int64_t PartInteger(const nlohmann::json* extension, std::string_view part, int64_t absent = 0);

}  // namespace vt::daemon::fleet
