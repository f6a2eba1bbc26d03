// The store's records as FHIR R4 resources (daemon/fleet): what each resource holds, its units,
// its ids, and that the patient is only a pseudonym.
#include "daemon/fleet/fhir_resources.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "daemon/fleet/fhir_outbox_encoder.h"
#include "daemon/fleet/fhir_time.h"
#include "daemon/fleet/fleet_identity.h"

namespace vt::daemon::fleet {
namespace {

using nlohmann::json;

FleetIdentity Identity() { return {"clinic-7", "unit-3", "a site secret of 32 bytes, really"}; }

StoredSession Session() {
  StoredSession session;
  session.id = 12;
  session.record.patient_id = "Jane Roe 1957";
  session.record.program = "shoulder week 3";
  session.record.started = "2024-05-01T09:30:00+02:00";
  session.record.clock = ClockKind::kVirtual;
  session.record.start_s = 100.0;
  return session;
}

Stored<ExerciseRecord> Exercise() {
  Stored<ExerciseRecord> exercise;
  exercise.id = 40;
  exercise.record.session_id = 12;
  exercise.record.index = 1;
  exercise.record.name = "shoulder flexion";
  exercise.record.prescription.amplitude = 0.8;
  exercise.record.prescription.hold_s = 2.5;
  exercise.record.prescription.wait_s = 1.0;
  exercise.record.prescription.speed = 0.75;
  exercise.record.prescription.repetitions = 10;
  exercise.record.sets = 3;
  exercise.record.target_rom_deg = 131.5;
  return exercise;
}

Stored<RepetitionRecord> Repetition(int index) {
  Stored<RepetitionRecord> repetition;
  repetition.id = 500 + index;
  RepetitionRecord& r = repetition.record;
  r.exercise_id = 40;
  r.index = index;
  r.start_s = 112.5;
  r.end_s = 118.75;
  r.parameters = {0.85, 2.0, 1.5, 0.9};
  r.metrics.trajectory_m = 0.0412;
  r.metrics.apex_m = 0.0237;
  r.metrics.hold_m = std::numeric_limits<double>::quiet_NaN();  // not measured
  r.metrics.hold_completion = 0.875;
  r.metrics.rom_elevation_deg = 121.5;
  r.metrics.rom_plane_deg = 12.25;
  r.metrics.rom_plane = "sagittal";
  r.metrics.score = 84.5;
  r.metrics.target_rom_deg = 118.25;
  r.metrics.checks = {
      {"ElbowRight", "point", "ShoulderRight", 0.031, 1.25, true, "Keep your elbow straight"},
      {"WristRight", "plane", "ElbowRight", 0.012, 0.0, false, ""}};
  r.adaptation = {{"amplitude", 0.8, 0.85, "apex reached with margin"}};
  return repetition;
}

// The component whose code is `code` (the first when there are several), or null.
const json* Component(const json& observation, const std::string& code) {
  for (const json& c : observation.at("component")) {
    if (c.at("code").at("coding").at(0).at("code") == code) return &c;
  }
  return nullptr;
}

bool IsFhirId(const std::string& id) {
  // FHIR R4's id type: [A-Za-z0-9\-\.]{1,64}.
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '.';
  });
}

TEST(FleetIdentity, PseudonymIsHmacSha256OfThePatientIdUnderTheSiteKey) {
  // RFC 4231, test case 2.
  const FleetIdentity identity{"s", "u", "Jefe"};
  EXPECT_EQ(PatientPseudonym(identity, "what do ya want for nothing?"),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  FleetIdentity other = Identity();
  other.pseudonym_key = "another site's secret, 32 bytes.";
  EXPECT_NE(PatientPseudonym(Identity(), "p1"), PatientPseudonym(other, "p1"));
  EXPECT_NE(PatientPseudonym(Identity(), "p1"), PatientPseudonym(Identity(), "p2"));
}

TEST(FleetIdentity, ResourceIdsAreFhirIdsThatDependOnEveryPart) {
  const std::string id = DeterministicResourceId(Identity(), "obs", {"a", "1"});
  EXPECT_TRUE(IsFhirId(id)) << id;
  EXPECT_EQ(id, DeterministicResourceId(Identity(), "obs", {"a", "1"}));
  EXPECT_NE(id, DeterministicResourceId(Identity(), "obs", {"a", "2"}));
  FleetIdentity other_unit = Identity();
  other_unit.unit_id = "unit-4";
  EXPECT_NE(id, DeterministicResourceId(other_unit, "obs", {"a", "1"}));
}

TEST(FhirTime, ReadsTheStoresTimestampsAndWritesUtcWithMilliseconds) {
  const auto local = ParseIsoTimestamp("2024-05-01T09:30:00+02:00");
  ASSERT_TRUE(local);
  EXPECT_EQ(*local, 1714548600.0);  // 07:30:00 UTC
  EXPECT_EQ(ParseIsoTimestamp("2024-05-01T07:30:00Z"), local);
  EXPECT_EQ(ParseIsoTimestamp("2024-05-01T07:30:00+00:00"), local);
  EXPECT_FALSE(ParseIsoTimestamp("2024-05-01 07:30:00"));
  EXPECT_FALSE(ParseIsoTimestamp("2024-13-01T07:30:00Z"));
  EXPECT_FALSE(ParseIsoTimestamp("2024-05-01T07:30:00+2:00"));
  EXPECT_EQ(FhirDateTime(*local + 12.25), "2024-05-01T07:30:12.250Z");
  EXPECT_EQ(FhirDateTime(*local + 59.9996), "2024-05-01T07:31:00.000Z");
}

TEST(FhirObservation, IsAFinalObservationOfTheEncounterBasedOnThePrescription) {
  const json o = ObservationResource(Identity(), Session(), Exercise(), Repetition(3));
  EXPECT_EQ(o["resourceType"], "Observation");
  EXPECT_EQ(o["status"], "final");
  EXPECT_EQ(o["id"], ObservationId(Identity(), Session(), 1, 3));
  EXPECT_TRUE(IsFhirId(o["id"]));
  EXPECT_EQ(o["encounter"]["reference"], "Encounter/" + EncounterId(Identity(), Session()));
  EXPECT_EQ(o["basedOn"][0]["reference"],
            "ServiceRequest/" + ServiceRequestId(Identity(), Session(), 1));
  EXPECT_EQ(o["category"][0]["coding"][0]["code"], "activity");
  EXPECT_EQ(o["identifier"][0]["value"], "session/12/exercise/1/repetition/3");
  // 09:30 +02:00 is 07:30 UTC; the repetition began 12.5 s into the session's clock.
  EXPECT_EQ(o["effectiveDateTime"], "2024-05-01T07:30:12.500Z");
  EXPECT_NE(o["id"], ObservationResource(Identity(), Session(), Exercise(), Repetition(4))["id"]);
}

TEST(FhirObservation, NamesThePatientOnlyByThePseudonym) {
  const json o = ObservationResource(Identity(), Session(), Exercise(), Repetition(0));
  EXPECT_EQ(o["subject"], json({{"type", "Patient"},
                                {"identifier",
                                 {{"system", "urn:vtherapist:site:clinic-7:patient"},
                                  {"value", PatientPseudonym(Identity(), "Jane Roe 1957")}}}}));
  EXPECT_EQ(o.dump().find("Jane"), std::string::npos);
  EXPECT_EQ(EncounterResource(Identity(), Session()).dump().find("Jane"), std::string::npos);
  EXPECT_EQ(ServiceRequestResource(Identity(), Session(), Exercise()).dump().find("Jane"),
            std::string::npos);
}

TEST(FhirObservation, MetricsAreComponentsWithUcumUnits) {
  const json o = ObservationResource(Identity(), Session(), Exercise(), Repetition(0));
  struct Expected {
    const char* code;
    double value;
    const char* unit;
  };
  for (const Expected& e :
       {Expected{"rom-elevation", 121.5, "deg"}, Expected{"rom-plane-angle", 12.25, "deg"},
        Expected{"target-rom-elevation", 118.25, "deg"},
        Expected{"trajectory-distance", 0.0412, "m"}, Expected{"apex-distance", 0.0237, "m"},
        Expected{"duration", 6.25, "s"}, Expected{"hold-time", 2.0, "s"},
        Expected{"score", 84.5, "1"}, Expected{"hold-completion", 0.875, "1"}}) {
    const json* c = Component(o, e.code);
    ASSERT_NE(c, nullptr) << e.code;
    EXPECT_EQ((*c)["valueQuantity"]["value"], e.value) << e.code;
    EXPECT_EQ((*c)["valueQuantity"]["code"], e.unit) << e.code;
    EXPECT_EQ((*c)["valueQuantity"]["system"], "http://unitsofmeasure.org") << e.code;
  }
  const json* hold = Component(o, "hold-distance");
  ASSERT_NE(hold, nullptr);
  EXPECT_FALSE(hold->contains("valueQuantity"));
  EXPECT_EQ((*hold)["dataAbsentReason"]["coding"][0]["code"], "unknown");
  EXPECT_EQ((*Component(o, "rom-plane"))["valueString"], "sagittal");
}

TEST(FhirObservation, EachConstraintCheckIsADeviationAndATimeViolated) {
  const json o = ObservationResource(Identity(), Session(), Exercise(), Repetition(0));
  std::vector<json> deviations, times;
  for (const json& c : o["component"]) {
    const std::string code = c["code"]["coding"][0]["code"];
    if (code == "constraint-deviation") deviations.push_back(c);
    if (code == "constraint-violated-time") times.push_back(c);
  }
  ASSERT_EQ(deviations.size(), 2u);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(deviations[0]["code"]["text"], "ElbowRight point constraint to ShoulderRight");
  EXPECT_EQ(deviations[0]["valueQuantity"]["value"], 0.031);
  EXPECT_EQ(deviations[0]["valueQuantity"]["code"], "m");
  EXPECT_EQ(deviations[0]["interpretation"][0]["coding"][0]["code"], "A");
  EXPECT_EQ(deviations[0]["interpretation"][0]["text"], "Keep your elbow straight");
  EXPECT_EQ(deviations[1]["interpretation"][0]["coding"][0]["code"], "N");
  EXPECT_EQ(times[0]["valueQuantity"]["value"], 1.25);
  EXPECT_EQ(times[0]["valueQuantity"]["code"], "s");
  EXPECT_EQ(o["note"][0]["text"],
            "Next repetition: amplitude 0.8 -> 0.85: apex reached with margin");
}

TEST(FhirObservation, WithoutTheSessionsClockStartItIsPlacedAtTheSessionsStart) {
  StoredSession old = Session();
  old.record.start_s = std::numeric_limits<double>::quiet_NaN();  // stored before version 5
  EXPECT_EQ(ObservationResource(Identity(), old, Exercise(), Repetition(0))["effectiveDateTime"],
            "2024-05-01T07:30:00.000Z");
  old.record.started = "not a time";
  EXPECT_FALSE(ObservationResource(Identity(), old, Exercise(), Repetition(0))
                   .contains("effectiveDateTime"));
}

TEST(FhirEncounter, IsFinishedWithTheOutcomeOnceTheSessionEnded) {
  StoredSession session = Session();
  json open = EncounterResource(Identity(), session);
  EXPECT_EQ(open["status"], "in-progress");
  EXPECT_EQ(open["period"], json({{"start", "2024-05-01T07:30:00.000Z"}}));
  // Only the unit's record: no outcome before the end.
  ASSERT_EQ(open["extension"].size(), 1u);
  EXPECT_EQ(open["extension"][0]["url"], kSessionRecordExtension);
  session.end = SessionEnd{"2024-05-01T10:05:30+02:00", SessionStatus::kStopped, "3 of 30"};
  const json ended = EncounterResource(Identity(), session);
  EXPECT_EQ(ended["resourceType"], "Encounter");
  EXPECT_EQ(ended["id"], open["id"]);  // the same resource, updated
  EXPECT_EQ(ended["status"], "finished");
  EXPECT_EQ(ended["class"]["code"], "VR");
  EXPECT_EQ(ended["period"]["end"], "2024-05-01T08:05:30.000Z");
  EXPECT_EQ(ended["extension"][0]["url"], kSessionOutcomeExtension);
  EXPECT_EQ(ended["extension"][0]["valueCode"], "stopped");
  EXPECT_EQ(ended["serviceType"]["text"], "shoulder week 3");
}

TEST(FhirServiceRequest, CarriesThePrescription) {
  const json r = ServiceRequestResource(Identity(), Session(), Exercise());
  EXPECT_EQ(r["resourceType"], "ServiceRequest");
  EXPECT_EQ(r["id"], ServiceRequestId(Identity(), Session(), 1));
  EXPECT_EQ(r["status"], "active");
  EXPECT_EQ(r["intent"], "order");
  EXPECT_EQ(r["code"]["text"], "shoulder flexion");
  EXPECT_EQ(r["code"]["coding"][0]["code"], kExerciseTherapySnomed);
  EXPECT_EQ(r["quantityQuantity"]["value"], 30);  // 10 repetitions x 3 sets
  const json& parameters = r["extension"][0]["extension"];
  EXPECT_EQ(r["extension"][0]["url"], kPrescriptionExtension);
  json by_url;
  for (const json& p : parameters) by_url[p["url"].get<std::string>()] = p;
  EXPECT_EQ(by_url["amplitude"]["valueDecimal"], 0.8);
  EXPECT_EQ(by_url["hold"]["valueQuantity"]["value"], 2.5);
  EXPECT_EQ(by_url["hold"]["valueQuantity"]["code"], "s");
  EXPECT_EQ(by_url["speed"]["valueDecimal"], 0.75);
  EXPECT_EQ(by_url["repetitions"]["valuePositiveInt"], 10);
  EXPECT_EQ(by_url["sets"]["valuePositiveInt"], 3);
  EXPECT_EQ(by_url["targetRangeOfMotion"]["valueQuantity"]["code"], "deg");
}

TEST(FhirOutboxEncoder, EntriesNameTheirResourceAndAreCompactJson) {
  const FhirOutboxEncoder encoder(Identity());
  const auto entries = encoder.RepetitionAdded(Session(), Exercise(), Repetition(2));
  ASSERT_EQ(entries.size(), 1u);
  const json payload = json::parse(entries[0].payload);
  EXPECT_EQ(entries[0].resource_type, "Observation");
  EXPECT_EQ(entries[0].resource_id, payload["id"]);
  EXPECT_EQ(entries[0].created, payload["effectiveDateTime"]);
  EXPECT_EQ(entries[0].payload.find('\n'), std::string::npos);
  // The same records, the same bytes: a resend is the same message.
  EXPECT_EQ(encoder.RepetitionAdded(Session(), Exercise(), Repetition(2)), entries);
  StoredSession ended = Session();
  ended.end = SessionEnd{"2024-05-01T10:00:00+02:00", SessionStatus::kCompleted, ""};
  const auto encounter = encoder.SessionEnded(ended, {});
  ASSERT_EQ(encounter.size(), 1u);
  EXPECT_EQ(encounter[0].resource_type, "Encounter");
  EXPECT_EQ(encounter[0].created, "2024-05-01T10:00:00+02:00");
}

}  // namespace
}  // namespace vt::daemon::fleet
