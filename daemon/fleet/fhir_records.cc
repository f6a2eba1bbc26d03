#include "daemon/fleet/fhir_records.h"

#include <limits>
#include <string_view>

#include "daemon/fleet/fhir_extension.h"
#include "daemon/fleet/fhir_resources.h"

namespace vt::daemon::fleet {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `object[key]` when it is a string, else "".
std::string Text(const json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto found = object.find(key);
  return found != object.end() && found->is_string() ? found->get<std::string>() : "";
}

std::string Pseudonym(const json& resource) {
  const auto subject = resource.find("subject");
  if (subject == resource.end() || !subject->is_object()) return "";
  const auto identifier = subject->find("identifier");
  return identifier == subject->end() ? "" : Text(*identifier, "value");
}

// The session's record from its kSessionRecordExtension (null: every field its default).
StoredSession SessionOfRecord(const json& resource, const json* record) {
  StoredSession session;
  session.id = PartInteger(record, "rowId");
  session.record.patient_id = Pseudonym(resource);
  session.record.started = PartString(record, "started");
  session.record.program = PartString(record, "program");
  session.record.clock =
      ParseClockKind(PartString(record, "clock")).value_or(ClockKind::kMonotonic);
  session.record.config_path = PartString(record, "configPath");
  session.record.start_s = PartDecimal(record, "clockStart");
  return session;
}

// A metric component's number: valueQuantity's value, NaN when it has a dataAbsentReason.
double ComponentValue(const json& component) {
  const auto quantity = component.find("valueQuantity");
  if (quantity == component.end()) return kNaN;
  const json* value = QuantityValue(*quantity);
  return value != nullptr ? value->get<double>() : kNaN;
}

std::string ComponentCode(const json& component) {
  const auto code = component.find("code");
  if (code == component.end() || !code->is_object()) return "";
  const auto coding = code->find("coding");
  if (coding == code->end() || !coding->is_array() || coding->empty()) return "";
  return Text(coding->front(), "code");
}

// Whether a constraint-deviation component's interpretation is A (abnormal: violated).
bool Violated(const json& component) {
  const auto interpretation = component.find("interpretation");
  if (interpretation == component.end() || !interpretation->is_array() || interpretation->empty()) {
    return false;
  }
  const auto coding = interpretation->front().find("coding");
  if (coding == interpretation->front().end() || !coding->is_array() || coding->empty()) {
    return false;
  }
  return Text(coding->front(), "code") == "A";
}

// The metric a component code names, in the repetition (fhir_resources.cc writes the codes).
double* MetricOf(RepetitionRecord& r, std::string_view code) {
  if (code == "amplitude") return &r.parameters.amplitude;
  if (code == "hold-time") return &r.parameters.hold_s;
  if (code == "wait-time") return &r.parameters.wait_s;
  if (code == "speed") return &r.parameters.speed;
  if (code == "trajectory-distance") return &r.metrics.trajectory_m;
  if (code == "apex-distance") return &r.metrics.apex_m;
  if (code == "hold-distance") return &r.metrics.hold_m;
  if (code == "hold-completion") return &r.metrics.hold_completion;
  if (code == "rom-elevation") return &r.metrics.rom_elevation_deg;
  if (code == "rom-plane-angle") return &r.metrics.rom_plane_deg;
  if (code == "target-rom-elevation") return &r.metrics.target_rom_deg;
  if (code == "score") return &r.metrics.score;
  return nullptr;  // "duration" is end - start, read from the record itself
}

}  // namespace

std::string ReferencedId(const json& resource, const char* field) {
  if (!resource.is_object()) return "";
  const auto found = resource.find(field);
  if (found == resource.end()) return "";
  const json& target = found->is_array() ? (found->empty() ? json() : found->front()) : *found;
  const std::string reference = Text(target, "reference");
  const size_t slash = reference.find('/');
  return slash == std::string::npos ? "" : reference.substr(slash + 1);
}

EncounterSession SessionOfEncounter(const json& encounter) {
  const json* record = FindExtension(encounter, kSessionRecordExtension);
  EncounterSession out;
  out.session = SessionOfRecord(encounter, record);
  // A unit that sent no record: FHIR's elements say the program and, in UTC, the start.
  if (record == nullptr) {
    out.session.record.program = Text(encounter.value("serviceType", json()), "text");
    out.session.record.started = Text(encounter.value("period", json()), "start");
  }
  if (const json* outcome = FindExtension(encounter, kSessionOutcomeExtension)) {
    SessionEnd end;
    end.status = ParseSessionStatus(Text(*outcome, "valueCode")).value_or(SessionStatus::kStopped);
    end.ended = PartString(record, "ended");
    if (end.ended.empty()) end.ended = Text(encounter.value("period", json()), "end");
    end.summary = PartString(record, "summary");
    out.session.end = std::move(end);
  }
  out.events_left_out = PartInteger(record, "eventsLeftOut");
  for (const json& extension : encounter.value("extension", json::array())) {
    if (!extension.is_object() || extension.value("url", "") != kSessionEventExtension) continue;
    Stored<EventRecord> event;
    event.record.session_id = out.session.id;
    event.record.time_s = PartDecimal(&extension, "time");
    event.record.kind = PartString(&extension, "kind");
    event.record.detail = PartString(&extension, "detail");
    out.events.push_back(std::move(event));
  }
  return out;
}

StoredSession SessionOfServiceRequest(const json& request) {
  return SessionOfRecord(request, FindExtension(request, kSessionRecordExtension));
}

Stored<ExerciseRecord> ExerciseOfServiceRequest(const json& request) {
  const json* record = FindExtension(request, kExerciseRecordExtension);
  const json* prescribed = FindExtension(request, kPrescriptionExtension);
  Stored<ExerciseRecord> exercise;
  exercise.id = PartInteger(record, "rowId");
  ExerciseRecord& e = exercise.record;
  e.session_id = PartInteger(FindExtension(request, kSessionRecordExtension), "rowId");
  e.index = static_cast<int>(PartInteger(record, "index"));
  e.name = Text(request.value("code", json()), "text");
  e.demonstration = PartString(record, "demonstration");
  e.prescription.amplitude = PartDecimal(prescribed, "amplitude");
  e.prescription.hold_s = PartDecimal(prescribed, "hold");
  e.prescription.wait_s = PartDecimal(prescribed, "wait");
  e.prescription.speed = PartDecimal(prescribed, "speed");
  e.prescription.repetitions = static_cast<int>(PartInteger(prescribed, "repetitions", 1));
  e.sets = static_cast<int>(PartInteger(prescribed, "sets", 1));
  e.target_rom_deg = PartDecimal(prescribed, "targetRangeOfMotion");
  return exercise;
}

Stored<RepetitionRecord> RepetitionOfObservation(const json& observation) {
  const json* record = FindExtension(observation, kRepetitionRecordExtension);
  Stored<RepetitionRecord> repetition;
  repetition.id = PartInteger(record, "rowId");
  RepetitionRecord& r = repetition.record;
  r.index = static_cast<int>(PartInteger(record, "index"));
  r.start_s = PartDecimal(record, "start");
  r.end_s = PartDecimal(record, "end");
  r.metrics.score_text = PartString(record, "scoreText");
  for (const json& component : observation.value("component", json::array())) {
    if (!component.is_object()) continue;
    const std::string code = ComponentCode(component);
    if (double* metric = MetricOf(r, code)) {
      *metric = ComponentValue(component);
    } else if (code == "tracked") {
      r.metrics.tracked = component.value("valueBoolean", true);
    } else if (code == "rom-plane") {
      r.metrics.rom_plane = Text(component, "valueString");
    } else if (code == "constraint-deviation") {
      const json* check = FindExtension(component, kConstraintCheckExtension);
      r.metrics.checks.push_back({PartString(check, "joint"), PartString(check, "type"),
                                  PartString(check, "reference"), ComponentValue(component), 0.0,
                                  Violated(component), PartString(check, "reminder")});
    } else if (code == "constraint-violated-time" && !r.metrics.checks.empty()) {
      // Written right after its check's deviation.
      r.metrics.checks.back().violated_s = ComponentValue(component);
    }
  }
  for (const json& note : observation.value("note", json::array())) {
    const json* change = FindExtension(note, kAdaptationChangeExtension);
    if (change == nullptr) continue;
    r.adaptation.push_back({PartString(change, "parameter"), PartDecimal(change, "from"),
                            PartDecimal(change, "to"), PartString(change, "reason")});
  }
  return repetition;
}

}  // namespace vt::daemon::fleet
