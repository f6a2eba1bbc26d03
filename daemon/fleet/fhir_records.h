// The fleet's FHIR R4 resources read back into the store's records (the inverse of
// fhir_resources.h), for the clinic's report from the hub's database: FHIR's elements give what
// they hold exactly (the metrics, the parameters, the prescription, the outcome), the unit's
// record extensions the rest (kSessionRecordExtension and the others). The patient is the
// pseudonym: the stored patient id never left the unit.
//
// Pure and lenient: the hub has checked each resource's shape (daemon/hub/result_message.h), and a
// field a resource lacks (a unit of an older version, an extension left out) reads as the
// record's default, the empty text or NaN, never as an error.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/store/records.h"

namespace vt::daemon::fleet {

// A session as its Encounter tells it: its record (patient_id is the pseudonym), its end, and its
// events in the unit's order (their ids are not sent: 0).
struct EncounterSession {
  StoredSession session;
  std::vector<Stored<EventRecord>> events;
  // Events the unit left out of the Encounter (kMaxEncounterEventBytes).
  int64_t events_left_out = 0;
};
EncounterSession SessionOfEncounter(const nlohmann::json& encounter);

// The session a ServiceRequest belongs to, from its copy of the session's record: what the report
// shows of a session whose Encounter has not arrived (it is still going on). No end.
StoredSession SessionOfServiceRequest(const nlohmann::json& request);

// The exercise a ServiceRequest prescribes, with its row id and its session's.
Stored<ExerciseRecord> ExerciseOfServiceRequest(const nlohmann::json& request);

// The repetition an Observation measured, with its row id (exercise_id is not sent: 0).
Stored<RepetitionRecord> RepetitionOfObservation(const nlohmann::json& observation);

// The id of the resource that `resource`'s `field` ("encounter", or "basedOn" for its first
// entry) refers to ("Encounter/enc-..." gives "enc-..."); empty when it has none.
std::string ReferencedId(const nlohmann::json& resource, const char* field);

}  // namespace vt::daemon::fleet
