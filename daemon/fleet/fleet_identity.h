// Who a unit is to the fleet, and the two things derived from that alone: the patient's
// pseudonym and the resources' deterministic ids (issue #23: "the patient only by a pseudonymous
// identifier, never a name"; a resource sent twice must be stored once downstream).
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace vt::daemon::fleet {

// The unit's place in the fleet, from [uplink] (config/uplink_config.h).
struct FleetIdentity {
  // The clinic (site) and the unit within it: [A-Za-z0-9-], 1..32 bytes each, as the MQTT topic
  // and the unit's certificate (CN = unit_id) use them.
  std::string site_id;
  std::string unit_id;
  // The site's secret for pseudonyms, >= 16 bytes: every unit of a site holds the same, so a
  // patient who moves between the site's units keeps one pseudonym, and a hub (or anyone who sees
  // the messages) without it cannot recompute a pseudonym from a patient id it guesses.
  std::string pseudonym_key;
};

// The FHIR identifier system of a site's patient pseudonyms: "urn:vtherapist:site:<site>:patient".
std::string PatientIdentifierSystem(const FleetIdentity& identity);

// The FHIR identifier system of a unit's records, "urn:vtherapist:unit:<unit>", whose values name
// the record in words ("session/12/exercise/0/repetition/3"), for a person reading the hub's data;
// the hub checks it against the unit in the message's topic.
std::string UnitRecordSystem(const FleetIdentity& identity);

// The patient's pseudonym: HMAC-SHA256 of `patient_id` under the site's key, as 64 lowercase hex
// digits. The same patient id gives the same pseudonym at every unit of the site; the stored
// patient id itself never leaves the unit.
std::string PatientPseudonym(const FleetIdentity& identity, std::string_view patient_id);

// A FHIR resource id (at most 64 of [A-Za-z0-9.-]) that depends only on `prefix` and `parts`:
// `prefix` ("obs", "enc", "sr"), '-', then the first 128 bits of SHA-256 over the unit id and the
// parts (joined with '|'), as 32 hex digits. The parts name the record: the session's start
// time and row id, the exercise's and repetition's positions. The start time is there so that a
// unit whose database is made anew (row ids from 1 again) does not reuse the old ids.
std::string DeterministicResourceId(const FleetIdentity& identity, std::string_view prefix,
                                    std::initializer_list<std::string_view> parts);

// SHA-256 of `data` as 64 lowercase hex digits (OpenSSL's libcrypto).
std::string Sha256Hex(std::string_view data);

}  // namespace vt::daemon::fleet
