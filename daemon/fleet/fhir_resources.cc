#include "daemon/fleet/fhir_resources.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>

#include "daemon/fleet/fhir_extension.h"
#include "daemon/fleet/fhir_time.h"

namespace vt::daemon::fleet {
namespace {

using nlohmann::json;

constexpr const char* kUcum = "http://unitsofmeasure.org";
constexpr const char* kSnomed = "http://snomed.info/sct";

json Identifier(const FleetIdentity& identity, const std::string& value) {
  return json::array({{{"system", UnitRecordSystem(identity)}, {"value", value}}});
}

json PatientReference(const FleetIdentity& identity, const StoredSession& session) {
  return {{"type", "Patient"},
          {"identifier",
           {{"system", PatientIdentifierSystem(identity)},
            {"value", PatientPseudonym(identity, session.record.patient_id)}}}};
}

// FHIR R4's strings are never empty (its JSON schema's pattern): an empty text is left out, and
// read back as empty (fhir_records.h).
json ExerciseTherapyCode(const std::string& text) {
  json code = {{"coding", json::array({{{"system", kSnomed},
                                        {"code", kExerciseTherapySnomed},
                                        {"display", "Exercise therapy"}}})}};
  if (!text.empty()) code["text"] = text;
  return code;
}

json MetricCode(std::string_view code, std::string_view display) {
  return {{"coding", json::array({{{"system", kMetricCodeSystem},
                                   {"code", std::string(code)},
                                   {"display", std::string(display)}}})},
          {"text", std::string(display)}};
}

// A UCUM quantity: `unit` is both the printed unit and its UCUM code ("deg", "m", "s", "1").
json Quantity(double value, std::string_view unit) {
  return {{"value", value}, {"unit", std::string(unit)}, {"system", kUcum}, {"code", unit}};
}

// A component with a quantity, or with dataAbsentReason "unknown" when `value` is NaN (the loop
// could not measure it) or not finite.
json QuantityComponent(std::string_view code, std::string_view display, double value,
                       std::string_view unit) {
  json component = {{"code", MetricCode(code, display)}};
  if (std::isfinite(value)) {
    component["valueQuantity"] = Quantity(value, unit);
  } else {
    component["dataAbsentReason"] = {
        {"coding",
         json::array({{{"system", "http://terminology.hl7.org/CodeSystem/data-absent-reason"},
                       {"code", "unknown"}}})}};
  }
  return component;
}

// The session's start on the wall clock, seconds since the epoch, when its text can be read.
std::optional<double> SessionStartEpoch(const StoredSession& session) {
  return ParseIsoTimestamp(session.record.started);
}

std::string RecordPath(const StoredSession& session) {
  return "session/" + std::to_string(session.id);
}

// The session's part of the unit's record (kSessionRecordExtension), without its end.
ComplexExtension SessionRecordExtension(const StoredSession& session) {
  const SessionRecord& r = session.record;
  ComplexExtension record(kSessionRecordExtension);
  record.Integer("rowId", session.id)
      .String("started", r.started)
      .String("program", r.program)
      .Code("clock", ClockKindName(r.clock))
      .String("configPath", r.config_path)
      .Decimal("clockStart", r.start_s);
  return record;
}

// The session's events as kSessionEventExtension entries, up to kMaxEncounterEventBytes; how
// many did not fit goes to `left_out`.
json EventExtensions(std::span<const Stored<EventRecord>> events, int64_t* left_out) {
  json out = json::array();
  size_t bytes = 0;
  for (const Stored<EventRecord>& event : events) {
    json extension = ComplexExtension(kSessionEventExtension)
                         .Decimal("time", event.record.time_s)
                         .String("kind", event.record.kind)
                         .String("detail", event.record.detail)
                         .json();
    bytes += extension.dump(-1, ' ', false, json::error_handler_t::replace).size();
    if (bytes > kMaxEncounterEventBytes) {
      ++*left_out;
      continue;
    }
    out.push_back(std::move(extension));
  }
  return out;
}

}  // namespace

std::string EncounterId(const FleetIdentity& identity, const StoredSession& session) {
  return DeterministicResourceId(identity, kEncounterIdPrefix,
                                 {session.record.started, std::to_string(session.id)});
}

std::string ServiceRequestId(const FleetIdentity& identity, const StoredSession& session,
                             int exercise_index) {
  return DeterministicResourceId(
      identity, kServiceRequestIdPrefix,
      {session.record.started, std::to_string(session.id), std::to_string(exercise_index)});
}

std::string ObservationId(const FleetIdentity& identity, const StoredSession& session,
                          int exercise_index, int repetition_index) {
  return DeterministicResourceId(
      identity, kObservationIdPrefix,
      {session.record.started, std::to_string(session.id), std::to_string(exercise_index),
       std::to_string(repetition_index)});
}

json EncounterResource(const FleetIdentity& identity, const StoredSession& session,
                       std::span<const Stored<EventRecord>> events) {
  json encounter = {
      {"resourceType", "Encounter"},
      {"id", EncounterId(identity, session)},
      {"identifier", Identifier(identity, RecordPath(session))},
      {"status", session.end ? "finished" : "in-progress"},
      {"class",
       {{"system", "http://terminology.hl7.org/CodeSystem/v3-ActCode"},
        {"code", "VR"},
        {"display", "virtual"}}},
      {"type", json::array({ExerciseTherapyCode("Exercise therapy with a virtual therapist")})},
      {"subject", PatientReference(identity, session)},
  };
  if (!session.record.program.empty()) {
    encounter["serviceType"] = {{"text", session.record.program}};
  }
  json period = json::object();
  json extensions = json::array();
  ComplexExtension record = SessionRecordExtension(session);
  if (auto start = SessionStartEpoch(session)) period["start"] = FhirDateTime(*start);
  if (session.end) {
    if (auto end = ParseIsoTimestamp(session.end->ended)) period["end"] = FhirDateTime(*end);
    extensions.push_back({{"url", kSessionOutcomeExtension},
                          {"valueCode", std::string(SessionStatusName(session.end->status))}});
    record.String("ended", session.end->ended).String("summary", session.end->summary);
  }
  int64_t events_left_out = 0;
  json event_extensions = EventExtensions(events, &events_left_out);
  if (events_left_out > 0) record.Integer("eventsLeftOut", events_left_out);
  extensions.push_back(record.json());
  for (json& event : event_extensions) extensions.push_back(std::move(event));
  encounter["extension"] = std::move(extensions);
  if (!period.empty()) encounter["period"] = period;
  return encounter;
}

json ServiceRequestResource(const FleetIdentity& identity, const StoredSession& session,
                            const Stored<ExerciseRecord>& exercise) {
  const ExerciseRecord& e = exercise.record;
  const motion::Prescription& p = e.prescription;
  json parameters = json::array({
      {{"url", "amplitude"}, {"valueDecimal", p.amplitude}},
      {{"url", "hold"}, {"valueQuantity", Quantity(p.hold_s, "s")}},
      {{"url", "wait"}, {"valueQuantity", Quantity(p.wait_s, "s")}},
      {{"url", "speed"}, {"valueDecimal", p.speed}},
      {{"url", "repetitions"}, {"valuePositiveInt", p.repetitions}},
      {{"url", "sets"}, {"valuePositiveInt", e.sets}},
  });
  if (std::isfinite(e.target_rom_deg)) {
    parameters.push_back(
        {{"url", "targetRangeOfMotion"}, {"valueQuantity", Quantity(e.target_rom_deg, "deg")}});
  }
  json request = {
      {"resourceType", "ServiceRequest"},
      {"id", ServiceRequestId(identity, session, e.index)},
      {"identifier",
       Identifier(identity, RecordPath(session) + "/exercise/" + std::to_string(e.index))},
      {"status", "active"},
      {"intent", "order"},
      {"code", ExerciseTherapyCode(e.name)},
      {"quantityQuantity",
       {{"value", p.repetitions * e.sets},
        {"unit", "repetitions"},
        {"system", kUcum},
        {"code", "{repetitions}"}}},
      {"subject", PatientReference(identity, session)},
      {"encounter", {{"reference", "Encounter/" + EncounterId(identity, session)}}},
      {"extension", json::array({{{"url", kPrescriptionExtension}, {"extension", parameters}},
                                 ComplexExtension(kExerciseRecordExtension)
                                     .Integer("rowId", exercise.id)
                                     .Integer("index", e.index)
                                     .String("demonstration", e.demonstration)
                                     .json(),
                                 SessionRecordExtension(session).json()})},
  };
  if (auto start = SessionStartEpoch(session)) request["authoredOn"] = FhirDateTime(*start);
  return request;
}

json ObservationResource(const FleetIdentity& identity, const StoredSession& session,
                         const Stored<ExerciseRecord>& exercise,
                         const Stored<RepetitionRecord>& repetition) {
  const RepetitionRecord& r = repetition.record;
  const RepetitionMetrics& m = r.metrics;
  const int exercise_index = exercise.record.index;
  json components = json::array({
      QuantityComponent("duration", "Repetition duration", r.end_s - r.start_s, "s"),
      QuantityComponent("amplitude", "Amplitude played", r.parameters.amplitude, "1"),
      QuantityComponent("hold-time", "Hold time played", r.parameters.hold_s, "s"),
      QuantityComponent("wait-time", "Wait time played", r.parameters.wait_s, "s"),
      QuantityComponent("speed", "Speed played", r.parameters.speed, "1"),
      {{"code", MetricCode("tracked", "Tracked enough to judge")}, {"valueBoolean", m.tracked}},
      QuantityComponent("trajectory-distance", "Mean end-effector distance to the exercise",
                        m.trajectory_m, "m"),
      QuantityComponent("apex-distance", "Distance at the apex", m.apex_m, "m"),
      QuantityComponent("hold-distance", "Largest distance from the hold point", m.hold_m, "m"),
      QuantityComponent("hold-completion", "Fraction of the hold held", m.hold_completion, "1"),
      QuantityComponent("rom-elevation", "Arm elevation reached", m.rom_elevation_deg, "deg"),
      QuantityComponent("rom-plane-angle", "Angle within the elevation plane", m.rom_plane_deg,
                        "deg"),
      QuantityComponent("target-rom-elevation", "Arm elevation the therapist played",
                        m.target_rom_deg, "deg"),
      QuantityComponent("score", "Compliance score (0-100)", m.score, "1"),
  });
  if (!m.rom_plane.empty()) {
    components.push_back(
        {{"code", MetricCode("rom-plane", "Elevation plane")}, {"valueString", m.rom_plane}});
  }
  for (const ConstraintCheckRecord& check : m.checks) {
    const std::string what = check.joint + " " + check.type + " constraint to " + check.reference;
    json deviation = QuantityComponent("constraint-deviation", "Largest constraint deviation",
                                       check.max_deviation_m, "m");
    deviation["code"]["text"] = what;
    deviation["extension"] = json::array({ComplexExtension(kConstraintCheckExtension)
                                              .String("joint", check.joint)
                                              .String("type", check.type)
                                              .String("reference", check.reference)
                                              .String("reminder", check.reminder)
                                              .json()});
    deviation["interpretation"] = json::array(
        {{{"coding",
           json::array(
               {{{"system", "http://terminology.hl7.org/CodeSystem/v3-ObservationInterpretation"},
                 {"code", check.violated ? "A" : "N"}}})},
          {"text", !check.violated          ? "kept"
                   : check.reminder.empty() ? "violated"
                                            : check.reminder}}});
    components.push_back(std::move(deviation));
    json violated = QuantityComponent("constraint-violated-time",
                                      "Time the constraint was violated", check.violated_s, "s");
    violated["code"]["text"] = what;
    components.push_back(std::move(violated));
  }
  json observation = {
      {"resourceType", "Observation"},
      {"id", ObservationId(identity, session, exercise_index, r.index)},
      {"identifier",
       Identifier(identity, RecordPath(session) + "/exercise/" + std::to_string(exercise_index) +
                                "/repetition/" + std::to_string(r.index))},
      {"basedOn",
       json::array({{{"reference",
                      "ServiceRequest/" + ServiceRequestId(identity, session, exercise_index)}}})},
      {"status", "final"},
      {"category",
       json::array({{{"coding",
                      json::array({{{"system",
                                     "http://terminology.hl7.org/CodeSystem/observation-category"},
                                    {"code", "activity"}}})}}})},
      {"code", MetricCode("exercise-repetition", "Therapeutic exercise repetition")},
      {"subject", PatientReference(identity, session)},
      {"encounter", {{"reference", "Encounter/" + EncounterId(identity, session)}}},
      {"component", std::move(components)},
      {"extension", json::array({ComplexExtension(kRepetitionRecordExtension)
                                     .Integer("rowId", repetition.id)
                                     .Integer("index", r.index)
                                     .Decimal("start", r.start_s)
                                     .Decimal("end", r.end_s)
                                     .String("scoreText", m.score_text)
                                     .json()})},
  };
  if (auto start = SessionStartEpoch(session)) {
    const double offset_s = std::isfinite(session.record.start_s) && std::isfinite(r.start_s)
                                ? r.start_s - session.record.start_s
                                : 0.0;
    observation["effectiveDateTime"] = FhirDateTime(*start + offset_s);
  }
  observation["code"]["text"] = "Therapeutic exercise repetition: " + exercise.record.name;
  if (!r.adaptation.empty()) {
    json notes = json::array();
    for (const AdaptationChangeRecord& change : r.adaptation) {
      std::string text = change.reason;
      if (!change.parameter.empty()) {
        char values[96];
        std::snprintf(values, sizeof values, "%s %g -> %g: ", change.parameter.c_str(), change.from,
                      change.to);
        text = values + text;
      }
      json note = {{"text", "Next repetition: " + text}};
      json record = ComplexExtension(kAdaptationChangeExtension)
                        .Code("parameter", change.parameter)
                        .Decimal("from", change.from)
                        .Decimal("to", change.to)
                        .String("reason", change.reason)
                        .json();
      // An extension with neither a value nor parts is not FHIR (R4's ext-1).
      if (!record["extension"].empty()) note["extension"] = json::array({std::move(record)});
      notes.push_back(std::move(note));
    }
    observation["note"] = std::move(notes);
  }
  return observation;
}

}  // namespace vt::daemon::fleet
