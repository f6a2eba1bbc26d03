#include "daemon/fleet/fhir_outbox_encoder.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "daemon/fleet/fhir_resources.h"

namespace vt::daemon::fleet {
namespace {

// The entry for `resource`. Text that is not UTF-8 (a name from an old file) is replaced rather
// than thrown on: the record must be stored, and one odd character is not worth losing it.
OutboxEntry Entry(const nlohmann::json& resource, std::string created) {
  return {resource.at("resourceType").get<std::string>(), resource.at("id").get<std::string>(),
          resource.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
          std::move(created)};
}

}  // namespace

std::vector<OutboxEntry> FhirOutboxEncoder::ExerciseBegun(
    const StoredSession& session, const Stored<ExerciseRecord>& exercise) const {
  return {Entry(ServiceRequestResource(identity_, session, exercise), session.record.started)};
}

std::vector<OutboxEntry> FhirOutboxEncoder::RepetitionAdded(
    const StoredSession& session, const Stored<ExerciseRecord>& exercise,
    const Stored<RepetitionRecord>& repetition) const {
  const nlohmann::json observation = ObservationResource(identity_, session, exercise, repetition);
  std::string created = observation.value("effectiveDateTime", session.record.started);
  return {Entry(observation, std::move(created))};
}

std::vector<OutboxEntry> FhirOutboxEncoder::SessionEnded(
    const StoredSession& session, std::span<const Stored<EventRecord>> events) const {
  return {Entry(EncounterResource(identity_, session, events),
                session.end ? session.end->ended : session.record.started)};
}

}  // namespace vt::daemon::fleet
