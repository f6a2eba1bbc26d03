// The store's records as HL7 FHIR R4 resources (issue #23), so any hospital system can take a
// unit's results: a performed repetition is an Observation with each metric as a component
// (UCUM units: degrees "deg", metres "m", seconds "s", unitless "1"), a session an Encounter, an
// exercise's prescription a ServiceRequest. Pure functions of the records and the unit's identity:
// the same records give the same JSON, ids included, so a resend is idempotent downstream.
//
// The patient appears only as a pseudonymous identifier (fleet_identity.h), never by the stored
// patient id or a name; nothing else patient-identifying is in the records.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "daemon/fleet/fleet_identity.h"
#include "daemon/store/records.h"

namespace vt::daemon::fleet {

// Where the codes that FHIR's own code systems lack are defined: this project's.
inline constexpr const char* kMetricCodeSystem = "urn:vtherapist:metric";
// SNOMED CT 229065009 "Exercise therapy (regime/therapy)": what a session and a prescription are.
inline constexpr const char* kExerciseTherapySnomed = "229065009";
// The extension that says how a session ended (completed, stopped, interrupted), which
// Encounter.status ("finished") cannot.
inline constexpr const char* kSessionOutcomeExtension = "urn:vtherapist:fhir:session-outcome";
// The extension carrying an exercise's prescription (amplitude, hold, wait, speed, repetitions,
// sets, target range of motion), which ServiceRequest has no elements for.
inline constexpr const char* kPrescriptionExtension = "urn:vtherapist:fhir:prescription";

// The unit's record, carried beside FHIR's elements: what the unit's store holds that those
// elements do not say exactly (the unit's own texts and row ids, the session's clock and events,
// each check's joint and reminder, each adaptation change's numbers), so that the clinic's report
// read from the hub (fhir_records.h) is the unit's own report. Complex extensions
// (fhir_extension.h) whose parts are named in their comments:
// - on the Encounter and on each ServiceRequest (a session whose Encounter has not arrived yet is
//   still reported): rowId, started (the unit's text), program, clock, configPath, clockStart;
//   on the Encounter also ended and summary.
inline constexpr const char* kSessionRecordExtension = "urn:vtherapist:fhir:session-record";
// - on the Encounter, one per event of the session in the store's order: time, kind, detail.
//   At most kMaxEncounterEventBytes of them, so an Encounter stays far below the broker's
//   packet limit; the rest are counted in the session record's part eventsLeftOut.
inline constexpr const char* kSessionEventExtension = "urn:vtherapist:fhir:session-event";
inline constexpr size_t kMaxEncounterEventBytes = 64 * 1024;
// - on each ServiceRequest: rowId, index, demonstration.
inline constexpr const char* kExerciseRecordExtension = "urn:vtherapist:fhir:exercise-record";
// - on each Observation: rowId, index, start and end (on the session's clock), scoreText.
inline constexpr const char* kRepetitionRecordExtension = "urn:vtherapist:fhir:repetition-record";
// - on each constraint-deviation component: joint, type, reference, reminder.
inline constexpr const char* kConstraintCheckExtension = "urn:vtherapist:fhir:constraint-check";
// - on each note of an Observation: parameter, from, to, reason.
inline constexpr const char* kAdaptationChangeExtension = "urn:vtherapist:fhir:adaptation-change";

// The prefixes of the resources' ids (DeterministicResourceId's `prefix`): what the hub checks a
// received id against.
inline constexpr const char* kEncounterIdPrefix = "enc";
inline constexpr const char* kServiceRequestIdPrefix = "sr";
inline constexpr const char* kObservationIdPrefix = "obs";

// The resources' ids: functions of the unit, the session's start time and row id, and the
// positions of the exercise in the session and the repetition in the exercise.
std::string EncounterId(const FleetIdentity& identity, const StoredSession& session);
std::string ServiceRequestId(const FleetIdentity& identity, const StoredSession& session,
                             int exercise_index);
std::string ObservationId(const FleetIdentity& identity, const StoredSession& session,
                          int exercise_index, int repetition_index);

// The session as an Encounter: "finished" once it has an end (the outcome in
// kSessionOutcomeExtension), "in-progress" before; class VR (the therapist is virtual), type
// exercise therapy, period from its start to its end, the program's name as serviceType's text,
// `events` (the session's, in the store's order) in kSessionEventExtension.
nlohmann::json EncounterResource(const FleetIdentity& identity, const StoredSession& session,
                                 std::span<const Stored<EventRecord>> events = {});

// The exercise's prescription as a ServiceRequest (status active, intent order) of the session's
// Encounter: code exercise therapy with the exercise's name, quantity the repetitions times the
// sets, the parameters in kPrescriptionExtension.
nlohmann::json ServiceRequestResource(const FleetIdentity& identity, const StoredSession& session,
                                      const Stored<ExerciseRecord>& exercise);

// One performed repetition as a final Observation (category activity, code.text naming the
// exercise) of the session's Encounter, based on the exercise's ServiceRequest. effectiveDateTime
// is its start on the wall clock (the session's start plus the repetition's offset on the session's
// clock; the session's start when that offset is unknown). Components: duration, the played
// parameters, whether it was tracked, every metric (a metric that was not measured has a
// dataAbsentReason instead of a value), and two per constraint check (its deviation, interpretation
// A when violated, and the seconds it was violated). The adaptation's changes are notes. Each
// carries its part of the unit's record (kRepetitionRecordExtension and the two after it).
nlohmann::json ObservationResource(const FleetIdentity& identity, const StoredSession& session,
                                   const Stored<ExerciseRecord>& exercise,
                                   const Stored<RepetitionRecord>& repetition);

}  // namespace vt::daemon::fleet
