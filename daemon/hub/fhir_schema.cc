#include "daemon/hub/fhir_schema.h"

#include <cerrno>
#include <cstdint>
#include <exception>
#include <fstream>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "base/errno_text.h"

namespace vt::daemon::hub {
namespace {

using nlohmann::json;

constexpr const char* kR4SchemaId = "http://hl7.org/fhir/json-schema/4.0";

// valijson's context ("<root>", "[component]", "[3]", "[valueQuantity]") as a FHIR path,
// "component[3].valueQuantity".
std::string ElementPath(const std::vector<std::string>& context) {
  std::string out;
  for (const std::string& part : context) {
    if (part == "<root>" || part.size() < 2) continue;
    const std::string inner = part.substr(1, part.size() - 2);
    const bool index = !inner.empty() && inner.find_first_not_of("0123456789") == std::string::npos;
    if (index) {
      out += "[" + inner + "]";
    } else {
      out += (out.empty() ? "" : ".") + inner;
    }
  }
  return out.empty() ? "the resource" : out;
}

// The first string longer than kMaxSchemaStringBytes or nesting deeper than kMaxSchemaDepth, as
// an error's reason; empty when there is none. Iterative: the nesting is what is being limited.
std::string OverLimits(const json& resource) {
  std::vector<std::pair<const json*, int>> pending = {{&resource, 1}};
  while (!pending.empty()) {
    const auto [value, depth] = pending.back();
    pending.pop_back();
    if (value->is_string()) {
      const size_t bytes = value->get_ref<const std::string&>().size();
      if (bytes > kMaxSchemaStringBytes) {
        return "a string of " + std::to_string(bytes) + " bytes, more than " +
               std::to_string(kMaxSchemaStringBytes);
      }
      continue;
    }
    if (!value->is_structured()) continue;
    if (depth > kMaxSchemaDepth) {
      return "nested deeper than " + std::to_string(kMaxSchemaDepth) + " levels";
    }
    for (const json& child : *value) pending.push_back({&child, depth + 1});
  }
  return "";
}

// The first valueInteger that is not a FHIR integer, as an error's reason naming its element;
// empty when there is none. FHIR R4's JSON schema gives integer a pattern, which JSON Schema
// applies to strings only, and "type": "number": so 1.5 and 2^40 would pass it. Recursive,
// run after OverLimits (the nesting is at most kMaxSchemaDepth).
std::string IntegerOutOfRange(const json& value, const std::string& path) {
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) {
      const std::string at = path.empty() ? key : path + "." + key;
      if (key == "valueInteger") {
        const bool fits = member.is_number_integer() &&
                          (member.is_number_unsigned()
                               ? member.get<uint64_t>() <= uint64_t{kMaxFhirInteger}
                               : member.get<int64_t>() >= kMinFhirInteger &&
                                     member.get<int64_t>() <= kMaxFhirInteger);
        if (!fits) {
          return at + ": " + member.dump().substr(0, 40) + " is not a FHIR integer (" +
                 std::to_string(kMinFhirInteger) + ".." + std::to_string(kMaxFhirInteger) + ")";
        }
        continue;
      }
      if (std::string found = IntegerOutOfRange(member, at); !found.empty()) return found;
    }
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      if (std::string found = IntegerOutOfRange(value[i], at); !found.empty()) return found;
    }
  }
  return "";
}

}  // namespace

struct FhirSchema::Definition {
  std::string resource_type;
  valijson::Schema schema;
};

FhirSchema::FhirSchema() : validator_(std::make_unique<valijson::Validator>()) {}
FhirSchema::~FhirSchema() = default;

std::vector<std::string> FhirSchema::UnitResourceTypes() {
  return {"Observation", "Encounter", "ServiceRequest"};
}

Result<std::unique_ptr<FhirSchema>> FhirSchema::Load(
    const std::string& path, const std::vector<std::string>& resource_types) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path, 0, "cannot read the FHIR schema: " + ErrnoText(errno)};
  const json document = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!document.is_object()) return Error{path, 0, "not JSON (HL7's fhir.schema.json is)"};
  if (document.value("id", "") != kR4SchemaId) {
    return Error{
        path, 0,
        "not FHIR R4's JSON schema (its \"id\" is not \"" + std::string(kR4SchemaId) + "\")"};
  }
  const auto definitions = document.find("definitions");
  if (definitions == document.end() || !definitions->is_object()) {
    return Error{path, 0, "has no \"definitions\""};
  }
  std::unique_ptr<FhirSchema> out(new FhirSchema());
  for (const std::string& type : resource_types) {
    if (!definitions->contains(type)) {
      return Error{path, 0, "has no definition of " + type};
    }
    // A root that is the one definition, its $refs resolved against the schema's definitions.
    const json root = {{"$ref", "#/definitions/" + type}, {"definitions", *definitions}};
    auto definition = std::make_unique<Definition>();
    definition->resource_type = type;
    try {
      valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
      parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(root), definition->schema);
    } catch (const std::exception& e) {
      return Error{path, 0, "the definition of " + type + " cannot be used: " + e.what()};
    }
    out->definitions_.push_back(std::move(definition));
  }
  return out;
}

Status FhirSchema::Check(const json& resource) const {
  if (!resource.is_object()) return Error{"fhir", 0, "not a JSON object"};
  const std::string type = resource.value("resourceType", "");
  const Definition* definition = nullptr;
  for (const auto& candidate : definitions_) {
    if (candidate->resource_type == type) definition = candidate.get();
  }
  if (definition == nullptr) {
    return Error{"fhir", 0, "resourceType \"" + type.substr(0, 40) + "\" is not checked here"};
  }
  if (std::string over = OverLimits(resource); !over.empty()) {
    return Error{"fhir", 0, over + " (the schema check's limit)"};
  }
  if (std::string out_of_range = IntegerOutOfRange(resource, ""); !out_of_range.empty()) {
    return Error{"fhir", 0, "does not conform to FHIR R4's " + type + ": " + out_of_range};
  }
  const valijson::adapters::NlohmannJsonAdapter target(resource);
  valijson::ValidationResults results;
  try {
    // The quick pass stops at the first failure; only a failure is walked again for its reasons.
    if (validator_->validate(definition->schema, target, nullptr)) return {};
    validator_->validate(definition->schema, target, &results);
  } catch (const std::exception& e) {
    // std::regex may refuse an input as too complex: the resource's fault, not the hub's.
    return Error{"fhir", 0, std::string("cannot be checked against FHIR R4: ") + e.what()};
  }
  valijson::ValidationResults::Error first;
  if (!results.popError(first)) return Error{"fhir", 0, "does not conform to FHIR R4"};
  return Error{"fhir", 0,
               "does not conform to FHIR R4's " + type + ": " + ElementPath(first.context) + ": " +
                   first.description};
}

}  // namespace vt::daemon::hub
