// The clinic's store of the units' results (issue #23): PostgreSQL through libpq (Debian's
// libpq-dev). One table, `resources`: the resource as received (jsonb) beside the columns a query
// needs without opening it (type, site, unit, patient pseudonym, encounter, time), keyed by the
// resource's id, so a resource delivered twice (MQTT's at-least-once) is stored once:
//
//   resources(id text primary key, resource_type, site, unit, patient, encounter, effective
//             timestamptz null, resource jsonb, received_at timestamptz, received_by text)
//   hub_schema(version integer)  -- 1
//
// And the quarantine, `rejected_messages`: every message the hub refused (its checks, or
// PostgreSQL's data checks), whole, so that a refusal loses nothing (the unit lets the row go
// once it has the receipt; uplink/receipt.h) and the clinic's engineer can see why and repair it:
//
//   rejected_messages(digest text primary key (SHA-256 of the message), topic, resource_id text
//                     null (when it could be read), reason, payload bytea, received_at,
//                     received_by)
//
// The quarantine came after version 1 and changes nothing a reader of `resources` relies on, so
// the version stays 1: an older hub or report works on a database that has it.
// The schema is made by the first hub that connects (under an advisory lock, so two hubs
// starting together do not race); a database made by a newer hub is refused. The libpq handle
// is owned here and never leaks out (STYLE.md, libgpiod).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "base/result.h"
#include "daemon/hub/result_message.h"

struct pg_conn;

namespace vt::daemon::hub {

// What Store did with a message.
enum class StoreOutcome {
  kStored,     // a new resource, committed
  kDuplicate,  // its id was there already; nothing changed
  kRefused,    // PostgreSQL refused its data (say, a \u0000 in a string jsonb cannot hold); the
               // message's fault, so retrying cannot help
};

class ResourceDatabase {
 public:
  // Connects to `conninfo` (a libpq connection string, "postgresql://..." or "key=value ...")
  // and makes or checks the schema. Errors name the database (never its password) and give
  // PostgreSQL's reason: unreachable, refused, or a schema of a newer hub.
  static Result<ResourceDatabase> Open(const std::string& conninfo);
  ResourceDatabase(ResourceDatabase&&) noexcept;
  ResourceDatabase& operator=(ResourceDatabase&&) noexcept;
  ~ResourceDatabase();

  // Inserts `message` in one transaction (BEGIN, INSERT ... ON CONFLICT (id) DO NOTHING,
  // COMMIT), `received_by` naming the hub. Returns after the commit: only then may the message
  // be acknowledged. An error is the database's, not the message's (the connection lost, the server
  // shutting down, a full disk): the caller keeps the message unacknowledged and reconnects.
  Result<StoreOutcome> Store(const ResultMessage& message, const std::string& received_by);

  // Keeps a refused message in the quarantine in one transaction: `topic` and `reason` as text
  // (bytes that are not ASCII become '?'; the payload is kept as its bytes), `resource_id` empty
  // when it could not be read, keyed by `digest` (uplink::MessageDigest of `payload`), so a
  // redelivery is kept once. Returns after the commit whether it was new. An error is the
  // database's (as Store's): the caller keeps the message unacknowledged.
  Result<bool> Quarantine(std::string_view topic, std::string_view payload,
                          const std::string& digest, const std::string& resource_id,
                          const std::string& reason, const std::string& received_by);

  // "database \"vtherapist\" on /run/postgresql:5432", for messages.
  const std::string& name() const { return name_; }

 private:
  explicit ResourceDatabase(pg_conn* connection, std::string name);
  // Runs `sql` (no parameters, no rows wanted); errors carry PostgreSQL's message.
  Status Execute(const char* sql);
  Error DatabaseError(const std::string& what) const;
  Status MakeSchema();

  std::unique_ptr<pg_conn, void (*)(pg_conn*)> connection_;
  std::string name_;
};

}  // namespace vt::daemon::hub
