// The fleet's resources read back into the store's records (daemon/fleet/fhir_records.h): every
// field the report shows comes back as the unit stored it, NaN and empty texts included, and the
// patient comes back as the pseudonym only.
#include "daemon/fleet/fhir_records.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/fleet/fhir_resources.h"
#include "daemon/fleet/fleet_identity.h"

namespace vt::daemon::fleet {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FleetIdentity Identity() { return {"clinic-7", "unit-3", "a site secret of 32 bytes, really"}; }

StoredSession Session() {
  StoredSession session;
  session.id = 12;
  session.record.patient_id = "Jane Roe 1957";
  session.record.program = "shoulder week 3";
  session.record.started = "2024-05-01T09:30:00+02:00";
  session.record.clock = ClockKind::kVirtual;
  session.record.config_path = "/etc/vtherapist/vtherapist.toml";
  session.record.start_s = 100.125;
  session.end = SessionEnd{"2024-05-01T09:52:10+02:00", SessionStatus::kStopped, "3 of 30"};
  return session;
}

Stored<ExerciseRecord> Exercise() {
  Stored<ExerciseRecord> exercise;
  exercise.id = 40;
  exercise.record.session_id = 12;
  exercise.record.index = 1;
  exercise.record.name = "shoulder flexion";
  exercise.record.demonstration = "/usr/share/vtherapist/exercises/flexion.bvh";
  exercise.record.prescription = {0.8, 2.5, 1.0, 0.75, 10};
  exercise.record.sets = 3;
  exercise.record.target_rom_deg = 131.5;
  return exercise;
}

Stored<RepetitionRecord> Repetition() {
  Stored<RepetitionRecord> repetition;
  repetition.id = 503;
  RepetitionRecord& r = repetition.record;
  r.index = 3;
  r.start_s = 112.5;
  r.end_s = 118.75;
  r.parameters = {0.85, 2.0, 1.5, 0.9};
  r.metrics.tracked = false;
  r.metrics.trajectory_m = 0.1 + 0.2;  // a double with 17 significant digits
  r.metrics.apex_m = 0.0237;
  r.metrics.hold_m = kNaN;
  r.metrics.hold_completion = 0.875;
  r.metrics.rom_elevation_deg = 121.5;
  r.metrics.rom_plane_deg = -12.25;
  r.metrics.rom_plane = "sagittal";
  r.metrics.score = 84.5;
  r.metrics.score_text = "Good!";
  r.metrics.target_rom_deg = kNaN;
  r.metrics.checks = {
      {"ElbowRight", "point", "ShoulderRight", 0.031, 1.25, true, "Keep your elbow straight"},
      {"WristRight", "plane", "ElbowRight", 0.012, 0.0, false, ""}};
  r.adaptation = {{"amplitude", 0.8, 0.85, "apex reached with margin"},
                  {"", kNaN, kNaN, "a line of an old database's log"}};
  return repetition;
}

// Doubles equal, NaN equal to NaN.
void ExpectSame(double expected, double actual, const char* what) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << what << ": " << actual;
  } else {
    EXPECT_EQ(expected, actual) << what;
  }
}

TEST(FhirRecords, AnEncounterGivesBackTheSessionItsEndAndItsEvents) {
  const std::vector<Stored<EventRecord>> events = {
      {1, {12, 1.0, "state", "idle -> countdown: start"}},
      {2, {12, 4.033333333333333, "button", "start tap"}},
      {3, {12, 30.5, "fault", ""}}};
  const StoredSession session = Session();
  const EncounterSession back = SessionOfEncounter(EncounterResource(Identity(), session, events));
  EXPECT_EQ(back.session.id, 12);
  EXPECT_EQ(back.session.record.patient_id, PatientPseudonym(Identity(), "Jane Roe 1957"));
  EXPECT_EQ(back.session.record.program, session.record.program);
  EXPECT_EQ(back.session.record.started, session.record.started);  // the unit's text, not UTC
  EXPECT_EQ(back.session.record.clock, ClockKind::kVirtual);
  EXPECT_EQ(back.session.record.config_path, session.record.config_path);
  EXPECT_EQ(back.session.record.start_s, 100.125);
  ASSERT_TRUE(back.session.end);
  EXPECT_EQ(back.session.end->ended, session.end->ended);
  EXPECT_EQ(back.session.end->status, SessionStatus::kStopped);
  EXPECT_EQ(back.session.end->summary, "3 of 30");
  ASSERT_EQ(back.events.size(), 3u);
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(back.events[i].record.time_s, events[i].record.time_s);
    EXPECT_EQ(back.events[i].record.kind, events[i].record.kind);
    EXPECT_EQ(back.events[i].record.detail, events[i].record.detail);
  }
  EXPECT_EQ(back.events_left_out, 0);
}

TEST(FhirRecords, AnEncounterKeepsItsFirstEventsAndCountsTheRest) {
  std::vector<Stored<EventRecord>> events;
  const std::string detail(1000, 'x');
  for (int i = 0; i < 200; ++i) events.push_back({i + 1, {12, 1.0 * i, "fault", detail}});
  const json encounter = EncounterResource(Identity(), Session(), events);
  EXPECT_LT(encounter.dump().size(), kMaxEncounterEventBytes + 4096);
  const EncounterSession back = SessionOfEncounter(encounter);
  ASSERT_GT(back.events.size(), 10u);
  EXPECT_EQ(back.events.size() + static_cast<size_t>(back.events_left_out), events.size());
  // The first ones are kept.
  EXPECT_EQ(back.events.back().record.time_s, static_cast<double>(back.events.size() - 1));
}

TEST(FhirRecords, AServiceRequestGivesBackTheExerciseAndItsSession) {
  const Stored<ExerciseRecord> exercise = Exercise();
  StoredSession open = Session();
  open.end.reset();
  const json request = ServiceRequestResource(Identity(), open, exercise);
  const Stored<ExerciseRecord> back = ExerciseOfServiceRequest(request);
  EXPECT_EQ(back.id, 40);
  EXPECT_EQ(back.record.session_id, 12);
  EXPECT_EQ(back.record.index, 1);
  EXPECT_EQ(back.record.name, exercise.record.name);
  EXPECT_EQ(back.record.demonstration, exercise.record.demonstration);
  EXPECT_EQ(back.record.prescription.amplitude, 0.8);
  EXPECT_EQ(back.record.prescription.hold_s, 2.5);
  EXPECT_EQ(back.record.prescription.wait_s, 1.0);
  EXPECT_EQ(back.record.prescription.speed, 0.75);
  EXPECT_EQ(back.record.prescription.repetitions, 10);
  EXPECT_EQ(back.record.sets, 3);
  EXPECT_EQ(back.record.target_rom_deg, 131.5);
  Stored<ExerciseRecord> untracked = exercise;
  untracked.record.target_rom_deg = kNaN;
  EXPECT_TRUE(
      std::isnan(ExerciseOfServiceRequest(ServiceRequestResource(Identity(), open, untracked))
                     .record.target_rom_deg));

  // A session still going on at the unit is known from its ServiceRequests alone.
  const StoredSession session = SessionOfServiceRequest(request);
  EXPECT_EQ(session.id, 12);
  EXPECT_EQ(session.record.started, open.record.started);
  EXPECT_EQ(session.record.program, open.record.program);
  EXPECT_EQ(session.record.config_path, open.record.config_path);
  EXPECT_EQ(session.record.patient_id, PatientPseudonym(Identity(), "Jane Roe 1957"));
  EXPECT_FALSE(session.end);
  EXPECT_EQ(ReferencedId(request, "encounter"), EncounterId(Identity(), open));
}

TEST(FhirRecords, AnObservationGivesBackTheRepetitionAsStored) {
  const Stored<RepetitionRecord> repetition = Repetition();
  const json observation = ObservationResource(Identity(), Session(), Exercise(), repetition);
  const Stored<RepetitionRecord> back = RepetitionOfObservation(observation);
  const RepetitionRecord& r = repetition.record;
  const RepetitionRecord& b = back.record;
  EXPECT_EQ(back.id, 503);
  EXPECT_EQ(b.index, 3);
  EXPECT_EQ(b.start_s, r.start_s);
  EXPECT_EQ(b.end_s, r.end_s);
  EXPECT_EQ(b.parameters.amplitude, r.parameters.amplitude);
  EXPECT_EQ(b.parameters.hold_s, r.parameters.hold_s);
  EXPECT_EQ(b.parameters.wait_s, r.parameters.wait_s);
  EXPECT_EQ(b.parameters.speed, r.parameters.speed);
  EXPECT_EQ(b.metrics.tracked, false);
  ExpectSame(r.metrics.trajectory_m, b.metrics.trajectory_m, "trajectory_m");
  ExpectSame(r.metrics.apex_m, b.metrics.apex_m, "apex_m");
  ExpectSame(r.metrics.hold_m, b.metrics.hold_m, "hold_m");
  ExpectSame(r.metrics.hold_completion, b.metrics.hold_completion, "hold_completion");
  ExpectSame(r.metrics.rom_elevation_deg, b.metrics.rom_elevation_deg, "rom_elevation_deg");
  ExpectSame(r.metrics.rom_plane_deg, b.metrics.rom_plane_deg, "rom_plane_deg");
  ExpectSame(r.metrics.score, b.metrics.score, "score");
  ExpectSame(r.metrics.target_rom_deg, b.metrics.target_rom_deg, "target_rom_deg");
  EXPECT_EQ(b.metrics.rom_plane, "sagittal");
  EXPECT_EQ(b.metrics.score_text, "Good!");
  EXPECT_EQ(b.metrics.checks, r.metrics.checks);
  ASSERT_EQ(b.adaptation.size(), 2u);
  EXPECT_EQ(b.adaptation[0], r.adaptation[0]);
  EXPECT_EQ(b.adaptation[1].parameter, "");
  EXPECT_TRUE(std::isnan(b.adaptation[1].from));
  EXPECT_EQ(b.adaptation[1].reason, r.adaptation[1].reason);
  EXPECT_EQ(ReferencedId(observation, "basedOn"), ServiceRequestId(Identity(), Session(), 1));
  // Through JSON text, as the hub stores and returns it.
  EXPECT_EQ(RepetitionOfObservation(json::parse(observation.dump())).record.metrics.trajectory_m,
            r.metrics.trajectory_m);
}

TEST(FhirRecords, AResourceWithoutTheUnitsRecordReadsAsDefaultsNotAsAnError) {
  json observation = ObservationResource(Identity(), Session(), Exercise(), Repetition());
  observation.erase("extension");
  for (json& component : observation["component"]) component.erase("extension");
  const Stored<RepetitionRecord> back = RepetitionOfObservation(observation);
  EXPECT_EQ(back.id, 0);
  EXPECT_TRUE(std::isnan(back.record.start_s));
  EXPECT_EQ(back.record.metrics.score, 84.5);  // FHIR's own elements still say it
  ASSERT_EQ(back.record.metrics.checks.size(), 2u);
  EXPECT_EQ(back.record.metrics.checks[0].joint, "");
  EXPECT_TRUE(back.record.metrics.checks[0].violated);

  json encounter = EncounterResource(Identity(), Session());
  encounter["extension"] = json::array({encounter["extension"][0]});  // the outcome only
  const EncounterSession session = SessionOfEncounter(encounter);
  EXPECT_EQ(session.session.record.program, "shoulder week 3");
  EXPECT_EQ(session.session.record.started, "2024-05-01T07:30:00.000Z");
  ASSERT_TRUE(session.session.end);
  EXPECT_EQ(session.session.end->status, SessionStatus::kStopped);
  EXPECT_EQ(SessionOfEncounter(json::object()).session.id, 0);
}

}  // namespace
}  // namespace vt::daemon::fleet
