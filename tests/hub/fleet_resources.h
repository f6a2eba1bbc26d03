// Real resources for the hub's tests: what a unit's outbox holds (daemon/fleet), built from
// records in code, so that what the hub is tested to accept is exactly what the units send.
#pragma once

#include <string>

#include "daemon/fleet/fhir_resources.h"
#include "daemon/fleet/fleet_identity.h"

namespace vt::test {

inline daemon::fleet::FleetIdentity Unit(const std::string& unit,
                                         const std::string& site = "clinic") {
  return {site, unit, "a site secret of 32 bytes, really"};
}

// Session `session_id` of patient "p-<session_id % 3>", one exercise.
inline daemon::StoredSession FleetSession(int session_id) {
  daemon::StoredSession session;
  session.id = session_id;
  session.record.patient_id = "p-" + std::to_string(session_id % 3);
  session.record.program = "shoulder week 3";
  session.record.started = "2024-05-01T09:30:00+02:00";
  session.record.start_s = 100.0;
  daemon::SessionEnd end;
  end.ended = "2024-05-01T09:45:00+02:00";
  end.status = daemon::SessionStatus::kCompleted;
  session.end = end;
  return session;
}

inline daemon::Stored<daemon::ExerciseRecord> FleetExercise(int session_id) {
  daemon::Stored<daemon::ExerciseRecord> exercise;
  exercise.id = session_id;
  exercise.record.session_id = session_id;
  exercise.record.index = 0;
  exercise.record.name = "shoulder flexion";
  exercise.record.prescription.repetitions = 5;
  exercise.record.sets = 1;
  return exercise;
}

// Repetition `index` of session `session_id` of `unit`, as the Observation's JSON text.
inline std::string ObservationText(const daemon::fleet::FleetIdentity& unit, int session_id,
                                   int index) {
  daemon::Stored<daemon::RepetitionRecord> repetition;
  repetition.id = index + 1;
  repetition.record.index = index;
  repetition.record.start_s = 110.0 + index * 8.0;
  repetition.record.end_s = 117.0 + index * 8.0;
  repetition.record.metrics.score = 80.0 + index % 20;
  return daemon::fleet::ObservationResource(unit, FleetSession(session_id),
                                            FleetExercise(session_id), repetition)
      .dump();
}
inline std::string EncounterText(const daemon::fleet::FleetIdentity& unit, int session_id) {
  return daemon::fleet::EncounterResource(unit, FleetSession(session_id)).dump();
}
inline std::string ServiceRequestText(const daemon::fleet::FleetIdentity& unit, int session_id) {
  return daemon::fleet::ServiceRequestResource(unit, FleetSession(session_id),
                                               FleetExercise(session_id))
      .dump();
}

}  // namespace vt::test
