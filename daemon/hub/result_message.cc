#include "daemon/hub/result_message.h"

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>

#include "daemon/fleet/fhir_resources.h"
#include "daemon/fleet/fhir_time.h"
#include "daemon/fleet/fleet_identity.h"

namespace vt::daemon::hub {
namespace {

using nlohmann::json;

constexpr size_t kMaxFleetIdLength = 32;  // config/uplink_config.h
constexpr size_t kIdHexDigits = 32;       // fleet_identity.h, DeterministicResourceId
constexpr size_t kPseudonymHexDigits = 64;

bool IsFleetId(std::string_view id) {
  return !id.empty() && id.size() <= kMaxFleetIdLength &&
         std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '-';
         });
}

bool IsLowerHex(std::string_view text, size_t digits) {
  return text.size() == digits && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// `text` in double quotes, cut at 80 bytes: an error line must stay one short line whatever a
// peer sent.
std::string Quote(std::string_view text) {
  constexpr size_t kShown = 80;
  std::string out = "\"" + std::string(text.substr(0, kShown));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return out + (text.size() > kShown ? "...\"" : "\"");
}

// The member `key` of `object` when it is there (object must be an object).
const json* Member(const json& object, const char* key) {
  const auto found = object.find(key);
  return found == object.end() ? nullptr : &*found;
}

// The JSON type's name, for "expected a string, got a number".
std::string TypeName(const json* value) {
  return value == nullptr ? "nothing" : value->type_name();
}

// The walk over one resource: each check returns the field's value or sets `error` (the first
// broken rule wins) and returns nothing.
class ShapeCheck {
 public:
  explicit ShapeCheck(std::string* error) : error_(error) {}

  bool failed() const { return !error_->empty(); }
  void Fail(const std::string& path, const std::string& reason) {
    if (error_->empty()) *error_ = path + ": " + reason;
  }

  const json* Object(const json& parent, const char* key, const std::string& path) {
    const json* value = Member(parent, key);
    if (value == nullptr || !value->is_object()) {
      Fail(path, "expected an object, got " + TypeName(value));
      return nullptr;
    }
    return value;
  }
  std::optional<std::string_view> String(const json& parent, const char* key,
                                         const std::string& path) {
    const json* value = Member(parent, key);
    if (value == nullptr || !value->is_string() || value->get_ref<const std::string&>().empty()) {
      Fail(path, value != nullptr && value->is_string()
                     ? "is empty"
                     : "expected a string, got " + TypeName(value));
      return std::nullopt;
    }
    return std::string_view(value->get_ref<const std::string&>());
  }
  // An optional string: nullopt when absent, an error when present and not a string.
  std::optional<std::string_view> OptionalString(const json& parent, const char* key,
                                                 const std::string& path) {
    if (Member(parent, key) == nullptr) return std::nullopt;
    return String(parent, key, path);
  }
  // A string among `codes`.
  template <size_t N>
  void Code(const json& parent, const char* key, const std::string& path,
            const std::array<std::string_view, N>& codes) {
    const auto value = String(parent, key, path);
    if (!value) return;
    if (std::find(codes.begin(), codes.end(), *value) == codes.end()) {
      Fail(path, Quote(*value) + " is not one of FHIR R4's codes");
    }
  }
  // "<Type>/<prefix>-<32 hex>", the reference's id.
  std::optional<std::string> Reference(const json& parent, const char* key, const std::string& path,
                                       std::string_view type, std::string_view prefix) {
    const json* object = Object(parent, key, path);
    if (object == nullptr) return std::nullopt;
    const auto reference = String(*object, "reference", path + ".reference");
    if (!reference) return std::nullopt;
    const std::string start = std::string(type) + "/" + std::string(prefix) + "-";
    if (reference->substr(0, start.size()) != start ||
        !IsLowerHex(reference->substr(start.size()), kIdHexDigits)) {
      Fail(path + ".reference", Quote(*reference) + " is not " + start + "<32 hex digits>");
      return std::nullopt;
    }
    return std::string(reference->substr(std::string(type).size() + 1));
  }
  // A FHIR dateTime with a zone, or empty when absent.
  std::string DateTime(const json& parent, const char* key, const std::string& path) {
    const auto value = OptionalString(parent, key, path);
    if (!value) return "";
    if (!fleet::IsFhirDateTimeWithZone(*value)) {
      Fail(path, Quote(*value) + " is not a FHIR dateTime with seconds and a zone");
      return "";
    }
    return std::string(*value);
  }

 private:
  std::string* error_;
};

// FHIR R4's status codes (ObservationStatus, EncounterStatus, RequestStatus) and RequestIntent.
constexpr std::array<std::string_view, 8> kObservationStatus = {
    "registered", "preliminary",      "final",  "amended", "corrected",
    "cancelled",  "entered-in-error", "unknown"};
constexpr std::array<std::string_view, 9> kEncounterStatus = {
    "planned",  "arrived",   "triaged",          "in-progress", "onleave",
    "finished", "cancelled", "entered-in-error", "unknown"};
constexpr std::array<std::string_view, 7> kRequestStatus = {
    "draft", "active", "on-hold", "revoked", "completed", "entered-in-error", "unknown"};
constexpr std::array<std::string_view, 9> kRequestIntent = {
    "proposal",     "plan",         "directive",      "order", "original-order",
    "reflex-order", "filler-order", "instance-order", "option"};

// The rules every type shares: identifier[0] names the topic's unit, the subject the topic's
// site's patient.
void CheckIdentity(ShapeCheck& check, const json& resource, const ResultsTopic& topic,
                   ResultMessage* out) {
  const fleet::FleetIdentity identity{topic.site, topic.unit, ""};
  const json* identifiers = Member(resource, "identifier");
  if (identifiers == nullptr || !identifiers->is_array() || identifiers->empty() ||
      !identifiers->front().is_object()) {
    check.Fail("identifier", "expected an array of identifiers, got " + TypeName(identifiers));
    return;
  }
  const auto system = check.String(identifiers->front(), "system", "identifier[0].system");
  if (!system) return;
  if (*system != fleet::UnitRecordSystem(identity)) {
    check.Fail("identifier[0].system",
               Quote(*system) + " is not this topic's unit " + Quote(topic.unit));
    return;
  }
  if (!check.String(identifiers->front(), "value", "identifier[0].value")) return;

  const json* subject = check.Object(resource, "subject", "subject");
  if (subject == nullptr) return;
  const json* patient = check.Object(*subject, "identifier", "subject.identifier");
  if (patient == nullptr) return;
  const auto patient_system = check.String(*patient, "system", "subject.identifier.system");
  if (!patient_system) return;
  if (*patient_system != fleet::PatientIdentifierSystem(identity)) {
    check.Fail("subject.identifier.system",
               Quote(*patient_system) + " is not this topic's site " + Quote(topic.site));
    return;
  }
  const auto pseudonym = check.String(*patient, "value", "subject.identifier.value");
  if (!pseudonym) return;
  if (!IsLowerHex(*pseudonym, kPseudonymHexDigits)) {
    check.Fail("subject.identifier.value", Quote(*pseudonym) + " is not a pseudonym (64 hex)");
    return;
  }
  out->patient = std::string(*pseudonym);
}

void CheckObservation(ShapeCheck& check, const json& resource, ResultMessage* out) {
  check.Code(resource, "status", "status", kObservationStatus);
  check.Object(resource, "code", "code");
  if (check.failed()) return;
  const json* components = Member(resource, "component");
  if (components == nullptr || !components->is_array() || components->empty()) {
    check.Fail("component", "expected a non-empty array, got " + TypeName(components));
    return;
  }
  for (size_t i = 0; i < components->size() && !check.failed(); ++i) {
    const std::string path = "component[" + std::to_string(i) + "]";
    if (!(*components)[i].is_object()) {
      check.Fail(path, "expected an object, got " + TypeName(&(*components)[i]));
      return;
    }
    check.Object((*components)[i], "code", path + ".code");
  }
  if (check.failed()) return;
  if (auto encounter = check.Reference(resource, "encounter", "encounter", "Encounter",
                                       fleet::kEncounterIdPrefix)) {
    out->encounter = *encounter;
  }
  if (check.failed()) return;
  out->effective = check.DateTime(resource, "effectiveDateTime", "effectiveDateTime");
}

void CheckEncounter(ShapeCheck& check, const json& resource, ResultMessage* out) {
  check.Code(resource, "status", "status", kEncounterStatus);
  if (check.failed()) return;
  const json* encounter_class = check.Object(resource, "class", "class");
  if (encounter_class == nullptr) return;
  if (!check.String(*encounter_class, "code", "class.code")) return;
  out->encounter = out->id;
  if (const json* period = Member(resource, "period")) {
    if (!period->is_object()) {
      check.Fail("period", "expected an object, got " + TypeName(period));
      return;
    }
    out->effective = check.DateTime(*period, "start", "period.start");
    if (!check.failed()) check.DateTime(*period, "end", "period.end");
  }
}

void CheckServiceRequest(ShapeCheck& check, const json& resource, ResultMessage* out) {
  check.Code(resource, "status", "status", kRequestStatus);
  check.Code(resource, "intent", "intent", kRequestIntent);
  check.Object(resource, "code", "code");
  if (check.failed()) return;
  if (auto encounter = check.Reference(resource, "encounter", "encounter", "Encounter",
                                       fleet::kEncounterIdPrefix)) {
    out->encounter = *encounter;
  }
  if (check.failed()) return;
  out->effective = check.DateTime(resource, "authoredOn", "authoredOn");
}

}  // namespace

Result<ResultsTopic> ParseResultsTopic(std::string_view topic) {
  const Error bad{std::string(topic.substr(0, 200)), 0,
                  "not a results topic vtherapist/<site>/<unit>/results (ids 1..32 of "
                  "[A-Za-z0-9-])"};
  constexpr std::string_view kStart = "vtherapist/", kEnd = "/results";
  if (topic.size() < kStart.size() + kEnd.size() || topic.substr(0, kStart.size()) != kStart ||
      topic.substr(topic.size() - kEnd.size()) != kEnd) {
    return bad;
  }
  const std::string_view middle =
      topic.substr(kStart.size(), topic.size() - kStart.size() - kEnd.size());
  const size_t slash = middle.find('/');
  if (slash == std::string_view::npos) return bad;
  ResultsTopic out{std::string(middle.substr(0, slash)), std::string(middle.substr(slash + 1))};
  if (!IsFleetId(out.site) || !IsFleetId(out.unit)) return bad;
  return out;
}

Result<ResultMessage> ParseResultMessage(std::string_view topic, std::string_view payload,
                                         size_t max_bytes, const FhirSchema* schema) {
  auto parsed_topic = ParseResultsTopic(topic);
  if (!parsed_topic) return parsed_topic.error();
  const std::string peer(topic);
  if (payload.empty()) return Error{peer, 0, "an empty message"};
  if (payload.size() > max_bytes) {
    return Error{peer, 0,
                 "a message of " + std::to_string(payload.size()) + " bytes, more than " +
                     std::to_string(max_bytes)};
  }
  json resource;
  try {
    resource = json::parse(payload);
  } catch (const json::parse_error& e) {
    return Error{peer, 0, "not JSON (byte " + std::to_string(e.byte) + ")"};
  } catch (const json::exception&) {
    // The parser's other refusal: a number too large for a double (out_of_range.406), found by
    // the fuzzer (RELIABILITY.md).
    return Error{peer, 0, "not JSON: a number out of range"};
  }
  if (!resource.is_object()) {
    return Error{peer, 0, "expected a FHIR resource (a JSON object), got " + TypeName(&resource)};
  }
  ResultMessage out;
  out.site = parsed_topic->site;
  out.unit = parsed_topic->unit;
  out.payload = payload;
  std::string error;
  ShapeCheck check(&error);
  const auto type = check.String(resource, "resourceType", "resourceType");
  if (!type) return Error{peer, 0, error};
  const char* prefix = *type == "Observation"      ? fleet::kObservationIdPrefix
                       : *type == "Encounter"      ? fleet::kEncounterIdPrefix
                       : *type == "ServiceRequest" ? fleet::kServiceRequestIdPrefix
                                                   : nullptr;
  if (prefix == nullptr) {
    return Error{
        peer, 0,
        "resourceType: " + Quote(*type) + " is not Observation, Encounter or ServiceRequest"};
  }
  out.resource_type = std::string(*type);
  const auto id = check.String(resource, "id", "id");
  if (!id) return Error{peer, 0, error};
  const std::string start = std::string(prefix) + "-";
  if (id->substr(0, start.size()) != start ||
      !IsLowerHex(id->substr(std::min(start.size(), id->size())), kIdHexDigits)) {
    return Error{peer, 0,
                 "id: " + Quote(*id) + " is not " + start + "<32 hex digits> (a " +
                     out.resource_type + " of a unit)"};
  }
  out.id = std::string(*id);
  CheckIdentity(check, resource, *parsed_topic, &out);
  if (!check.failed()) {
    if (out.resource_type == "Observation") {
      CheckObservation(check, resource, &out);
    } else if (out.resource_type == "Encounter") {
      CheckEncounter(check, resource, &out);
    } else {
      CheckServiceRequest(check, resource, &out);
    }
  }
  if (check.failed()) return Error{peer, 0, out.resource_type + " " + out.id + ": " + error};
  if (schema != nullptr) {
    if (auto conforms = schema->Check(resource); !conforms) {
      return Error{peer, 0, out.resource_type + " " + out.id + ": " + conforms.error().reason};
    }
  }
  return out;
}

std::string RejectedResourceId(std::string_view payload, size_t max_bytes) {
  if (payload.empty() || payload.size() > max_bytes) return "";
  json resource;
  try {
    resource = json::parse(payload, nullptr, /*allow_exceptions=*/false);
  } catch (const json::exception&) {
    return "";
  }
  if (!resource.is_object()) return "";
  const json* id = Member(resource, "id");
  if (id == nullptr || !id->is_string()) return "";
  const std::string& text = id->get_ref<const std::string&>();
  constexpr size_t kMaxFhirIdLength = 64;
  const bool fhir_id = !text.empty() && text.size() <= kMaxFhirIdLength &&
                       std::all_of(text.begin(), text.end(), [](char c) {
                         return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                                (c >= '0' && c <= '9') || c == '-' || c == '.';
                       });
  return fhir_id ? text : "";
}

}  // namespace vt::daemon::hub
