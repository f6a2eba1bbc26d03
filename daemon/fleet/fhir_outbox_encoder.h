// The store's outbox encoder for the fleet (daemon/store/outbox.h): each record the store writes
// becomes its FHIR R4 resource (fhir_resources.h) as compact JSON. The service sets it on its
// store when [uplink] is enabled.
#pragma once

#include <utility>
#include <vector>

#include "daemon/fleet/fleet_identity.h"
#include "daemon/store/outbox.h"

namespace vt::daemon::fleet {

class FhirOutboxEncoder : public OutboxEncoder {
 public:
  explicit FhirOutboxEncoder(FleetIdentity identity) : identity_(std::move(identity)) {}

  // A ServiceRequest; created at the session's start.
  std::vector<OutboxEntry> ExerciseBegun(const StoredSession& session,
                                         const Stored<ExerciseRecord>& exercise) const override;
  // An Observation; created at the repetition's wall-clock start (its effectiveDateTime), or
  // the session's start when that is unknown.
  std::vector<OutboxEntry> RepetitionAdded(
      const StoredSession& session, const Stored<ExerciseRecord>& exercise,
      const Stored<RepetitionRecord>& repetition) const override;
  // The finished Encounter with the session's events; created at the session's end.
  std::vector<OutboxEntry> SessionEnded(const StoredSession& session,
                                        std::span<const Stored<EventRecord>> events) const override;

  const FleetIdentity& identity() const { return identity_; }

 private:
  FleetIdentity identity_;
};

}  // namespace vt::daemon::fleet
