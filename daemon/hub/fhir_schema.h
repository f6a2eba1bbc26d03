// HL7's FHIR R4 JSON schema (config/fhir/fhir.schema.json, CC0) as a check of one resource
// (issue #23: the hub "validates every message (schema, ...)"): the resource must conform to the
// schema's definition of its resourceType, every element, data type, code list and pattern of
// it. valijson (Debian's header-only libvalijson-dev) does the validating.
//
// valijson matches the schema's patterns with std::regex, which recurses once per character:
// a string of some tens of thousands of bytes overflows the stack (about 30 KB in an optimised
// build, 8 KB under AddressSanitizer, on an 8 MiB stack). So before the schema, a resource's
// strings are limited to kMaxSchemaStringBytes and its nesting to kMaxSchemaDepth, far above
// anything a unit writes (its longest string is a path, its deepest element 8 levels down) and
// far below what the regex and valijson's own recursion can take.
//
// Not thread-safe (valijson's validator caches compiled patterns): one per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/result.h"

namespace valijson {
class Schema;
class Validator;
}  // namespace valijson

namespace vt::daemon::hub {

// The longest string, in bytes, and the deepest nesting (objects and arrays) a checked resource
// may hold (see the file's comment).
inline constexpr size_t kMaxSchemaStringBytes = 2048;
inline constexpr int kMaxSchemaDepth = 32;
// FHIR R4's integer: 32 bits, signed. The schema alone does not hold a valueInteger to it
// (fhir_schema.cc says why), so Check does.
inline constexpr int64_t kMinFhirInteger = -2147483648LL;
inline constexpr int64_t kMaxFhirInteger = 2147483647LL;

class FhirSchema {
 public:
  // The resource types the units send (daemon/fleet/fhir_resources.h).
  static std::vector<std::string> UnitResourceTypes();

  // Reads the schema at `path` and prepares the definitions of `resource_types`. Errors name the
  // file: cannot be read, not JSON, not FHIR R4's schema (its "id" is not
  // http://hl7.org/fhir/json-schema/4.0), no definition of a type, or one valijson cannot use.
  static Result<std::unique_ptr<FhirSchema>> Load(
      const std::string& path,
      const std::vector<std::string>& resource_types = UnitResourceTypes());
  ~FhirSchema();
  FhirSchema(const FhirSchema&) = delete;
  FhirSchema& operator=(const FhirSchema&) = delete;

  // Whether `resource` conforms to the definition of its resourceType. The error's reason says
  // where and what, one short line: "component[3].valueQuantity.code: does not match the pattern
  // of a FHIR code" style, as valijson words it, the deepest failure first; a resourceType not
  // prepared, a string or a nesting over the limits, a valueInteger that is not a 32-bit integer
  // are errors too. Error::file is "fhir".
  Status Check(const nlohmann::json& resource) const;

 private:
  struct Definition;
  FhirSchema();

  std::vector<std::unique_ptr<Definition>> definitions_;
  std::unique_ptr<valijson::Validator> validator_;
};

}  // namespace vt::daemon::hub
