// What the hub accepts from the broker (issue #23): one FHIR R4 resource per message, as a unit's
// uplink publishes it (daemon/fleet/fhir_resources.h), on that unit's topic. Every message is
// checked here before anything is stored: its size, that it is JSON, the resource's shape as far
// as the hub's tables and the report need it, and that the site and unit it names are those of
// its topic. The broker's ACL (config/mosquitto/acl, use_identity_as_username) already lets a
// unit's certificate write only its own topic, so a resource that names another unit in its
// identifiers is refused here.
//
// Pure: no I/O (the schema is read beforehand), no clock; the fuzz harness
// (tests/fuzz/result_message_fuzz.cc) drives it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "base/result.h"
#include "daemon/hub/fhir_schema.h"

namespace vt::daemon::hub {

// The broker's max_packet_size (config/mosquitto/vtherapist.conf): a repetition's Observation is
// a few KiB, anything near this is not one of ours.
inline constexpr size_t kDefaultMaxMessageBytes = 262144;

// The site and unit of a results topic, "vtherapist/<site>/<unit>/results".
struct ResultsTopic {
  std::string site;
  std::string unit;
};

// Errors name the topic: not four levels, not vtherapist/.../results, or an id that is not
// 1..32 of [A-Za-z0-9-] (config/uplink_config.h's rule for site_id and unit_id).
Result<ResultsTopic> ParseResultsTopic(std::string_view topic);

// A checked message: the resource as received and what the hub's table extracts from it.
struct ResultMessage {
  std::string resource_type;  // "Observation", "Encounter" or "ServiceRequest"
  std::string id;             // "obs-", "enc-" or "sr-" and 32 lowercase hex digits
  std::string site;
  std::string unit;
  std::string patient;  // the pseudonym, 64 lowercase hex digits
  // The Encounter the resource belongs to (an Encounter's own id).
  std::string encounter;
  // When it happened, a FHIR dateTime with a zone: an Observation's effectiveDateTime, an
  // Encounter's period.start, a ServiceRequest's authoredOn; empty when the unit did not know.
  std::string effective;
  std::string_view payload;  // the JSON text, as received (points into the caller's payload)
};

// Checks one message. The rules, in order (the first broken one is the error's reason):
//  - 1..max_bytes bytes; the topic as ParseResultsTopic;
//  - a JSON object whose resourceType is Observation, Encounter or ServiceRequest, whose id is
//    its type's prefix (daemon/fleet/fhir_resources.h), '-' and 32 lowercase hex digits;
//  - identifier[0].system is the topic's unit's record system ("urn:vtherapist:unit:<unit>");
//  - subject.identifier.system is the topic's site's patient system and its value a pseudonym;
//  - status is one of FHIR R4's codes for the type; an Observation has a code, a non-empty
//    component array whose entries have codes, and an encounter reference; an Encounter a class;
//    a ServiceRequest an intent (FHIR's codes), a code and an encounter reference;
//  - the time (see ResultMessage::effective), when present, is a FHIR dateTime with a zone;
//  - with a `schema`, the resource conforms to FHIR R4's JSON schema (fhir_schema.h), checked
//    last as the costliest (about 0.1-0.2 ms a resource; BENCHMARKS.md).
// Errors: Error{topic, 0, reason}, the reason naming the field ("subject.identifier.system:
// \"urn:vtherapist:site:b:patient\" is not this topic's site \"a\"").
Result<ResultMessage> ParseResultMessage(std::string_view topic, std::string_view payload,
                                         size_t max_bytes = kDefaultMaxMessageBytes,
                                         const FhirSchema* schema = nullptr);

// The resource id of a message ParseResultMessage refused, when it can still be read (a JSON
// object of at most `max_bytes` whose "id" is a FHIR id, 1..64 of [A-Za-z0-9.-]), so the unit can
// be told it was rejected; empty otherwise.
std::string RejectedResourceId(std::string_view payload,
                               size_t max_bytes = kDefaultMaxMessageBytes);

}  // namespace vt::daemon::hub
