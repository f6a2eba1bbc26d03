// The outbox: results waiting to leave the unit (issue #23). Each row is one resource (a FHIR R4
// resource as JSON, daemon/fleet) written in the same transaction as the record it comes from,
// so a repetition is never stored without its row nor its row without it; the uplink
// (daemon/uplink) sends the rows in order and deletes each only once the clinic's hub has
// confirmed it (the broker's acknowledgement, then the hub's receipt: daemon/uplink/receipt.h).
// The store knows nothing of FHIR: what a record becomes is the OutboxEncoder's business.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "daemon/store/records.h"

namespace vt::daemon {

// One resource to send.
struct OutboxEntry {
  std::string resource_type;  // "Observation", "Encounter", "ServiceRequest"
  // The resource's id, the same every time the same record is encoded (a resend is idempotent).
  std::string resource_id;
  std::string payload;  // the resource, JSON
  // When its record happened, ISO-8601 (the store reads no clock): the age of what waits.
  std::string created;

  bool operator==(const OutboxEntry&) const = default;
};

// A row of the outbox: its sequence number (> 0, increasing in the order rows were written and
// never reused, so the uplink sends in order and a receiver can see a gap) and its entry.
struct OutboxRow {
  int64_t seq = 0;
  OutboxEntry entry;
};

// The outbox's state, for the kiosk's screen and STATUS=.
struct OutboxCounts {
  int64_t pending = 0;  // rows waiting to be sent (or confirmed by the hub)
  // Entries refused since the database was made because the outbox was full (the oldest are
  // kept), or because their record could not be encoded.
  int64_t refused = 0;
  std::string oldest_created;  // `created` of the oldest pending row; empty when none waits
};

// Turns the store's records into outbox entries as they are written; called by the store inside
// the write's transaction, with the rows as they now stand (ids included). Must not write to the
// store; should not throw (an exception counts the entries as refused and the record is still
// stored).
class OutboxEncoder {
 public:
  virtual ~OutboxEncoder() = default;
  // An exercise of `session` began (its prescription).
  virtual std::vector<OutboxEntry> ExerciseBegun(const StoredSession& session,
                                                 const Stored<ExerciseRecord>& exercise) const = 0;
  // A repetition of `exercise` was performed.
  virtual std::vector<OutboxEntry> RepetitionAdded(
      const StoredSession& session, const Stored<ExerciseRecord>& exercise,
      const Stored<RepetitionRecord>& repetition) const = 0;
  // `session` ended (its `end` is set): completed, stopped, or found interrupted at a start.
  // `events` are the session's, as Events() reads them.
  virtual std::vector<OutboxEntry> SessionEnded(
      const StoredSession& session, std::span<const Stored<EventRecord>> events) const = 0;
};

}  // namespace vt::daemon
