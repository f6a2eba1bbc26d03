// The hub's work (issue #23): the units' results from the broker into PostgreSQL. An MQTT 5
// shared subscription, $share/<group>/vtherapist/+/+/results, so several hubs with the same group
// split the stream (the broker hands each message to one of them); each message is checked
// (result_message.h) and stored (resource_database.h) inside the library's message callback, and
// its PUBACK leaves only after the commit (uplink::MqttSettings::acknowledge_after_callback). So:
//  - a hub killed anywhere loses nothing: what it had not acknowledged stays in its persistent
//    session at the broker and comes again when it reconnects with the same client id;
//  - a message delivered twice (a redelivery, a unit's resend) is stored once: the resource id is
//    the table's key;
//  - after the commit the unit is sent a receipt (daemon/uplink/receipt.h; QoS 0,
//    result_ingest.cc says why), and only then does its uplink delete the row: a broker killed
//    with messages it had acknowledged but not yet delivered loses nothing, since the unit
//    offers again what has no receipt;
//  - a bad message (its checks, FHIR R4's schema among them, or PostgreSQL's data checks) is
//    counted, logged (throttled), kept whole in the database's quarantine
//    (resource_database.h), acknowledged and receipted: "rejected <id>" and "rejected-message
//    <digest of the message>" when its resource id can be read (the id may not be the unit's
//    row's), "unreadable <digest>" when not (uplink/receipt.h). Sending it again cannot make it
//    good, it must not stop the stream, and its unit must not offer it forever;
//    the quarantine and the unit's own records keep what it held;
//  - a store that fails (the database away) keeps the message unacknowledged: the connection to
//    the broker is dropped without a PUBACK, and both connections are made again after a backoff.
//
// Single-threaded: the caller's loop calls Step. Never throws.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "daemon/hub/fhir_schema.h"
#include "daemon/hub/resource_database.h"
#include "daemon/hub/result_message.h"
#include "daemon/hub/throttled_log.h"
#include "daemon/uplink/mqtt_client.h"
#include "daemon/uplink/receipt.h"

namespace vt::daemon::hub {

struct IngestOptions {
  // The broker and the hub's identity (certificate CN "hub"; a client id of its own per hub,
  // stable across restarts: it names the persistent session). The ingest sets mqtt5 and
  // acknowledge_after_callback itself.
  uplink::MqttSettings mqtt;
  // The hubs that share the stream: the shared subscription's group, 1..64 of [A-Za-z0-9_-].
  std::string share_group = "vtherapist-hubs";
  // The libpq connection string of the clinic's database.
  std::string conninfo;
  size_t max_message_bytes = kDefaultMaxMessageBytes;
  // HL7's FHIR R4 schema every resource must conform to (fhir_schema.h; vtherapist-hub loads
  // config's [fhir] schema). Null: only result_message.h's own checks.
  std::shared_ptr<const FhirSchema> schema;
  // Seconds before the first reconnection (broker or database), doubled after each failure up to
  // the maximum.
  double reconnect_min_s = 1.0;
  double reconnect_max_s = 30.0;
};

// "$share/<group>/vtherapist/+/+/results".
std::string SharedResultsSubscription(const std::string& share_group);

// What the hub did, since it started.
struct IngestCounts {
  int64_t received = 0;     // messages the broker handed over (redeliveries included)
  int64_t stored = 0;       // resources new to the database, committed
  int64_t duplicates = 0;   // resources the database had already (a resend, a redelivery)
  int64_t rejected = 0;     // messages refused by the checks or by PostgreSQL's data checks
  int64_t quarantined = 0;  // rejected messages new to the quarantine (a redelivery is not)
  // Stores that failed for the database's sake; each message stayed unacknowledged.
  int64_t database_failures = 0;
  int64_t connection_failures = 0;  // broker connections lost or refused
  int64_t receipts = 0;             // receipts queued for the units
  // Receipts written to the broker's connection; receipts less this waits in the hub.
  int64_t receipts_sent = 0;
};

class ResultIngest {
 public:
  explicit ResultIngest(IngestOptions options);

  // One turn at `now_s` (any monotonic seconds): (re)connects the database and the broker when
  // due, runs the network for up to `timeout_ms` (storing what arrives), sleeps that long while
  // waiting for a backoff.
  void Step(double now_s, int timeout_ms);
  // Disconnects cleanly (the persistent session stays at the broker).
  void Stop();

  // Connected to both and the subscription granted.
  bool subscribed() const { return subscribed_; }
  const IngestCounts& counts() const { return counts_; }
  // The last failure's message, empty when none yet.
  const std::string& last_error() const { return last_error_; }
  const IngestOptions& options() const { return options_; }

 private:
  void OnMessage(std::string_view topic, std::string_view payload);
  // Quarantines a refused message, counts and logs it, and receipts it to its unit; a
  // quarantine that fails keeps it unacknowledged, as a failed store does.
  void Reject(std::string_view topic, std::string_view payload, const std::string& resource_id,
              const std::string& reason);
  // Publishes the receipt of `resource_id` (nothing when empty) on the receipts topic of the unit
  // whose results topic is `topic`.
  void SendReceipt(std::string_view topic, uplink::ReceiptOutcome outcome,
                   const std::string& resource_id);
  void TryConnect(double now_s);
  // Drops the broker connection without writing anything more; the next try after the backoff.
  void FailConnection(double now_s, const std::string& why);
  // Drops both connections (a store failed); the database is tried again after the backoff.
  void FailDatabase(double now_s, const std::string& why);
  void LogChange(const std::string& line);

  IngestOptions options_;
  std::optional<ResourceDatabase> database_;
  std::unique_ptr<uplink::MqttClient> client_;
  bool connected_ = false;
  bool subscribed_ = false;
  bool subscription_refused_ = false;
  double now_s_ = 0;
  double next_attempt_s_ = -1e300;
  double backoff_s_ = 0;
  std::string store_error_;
  IngestCounts counts_;
  std::string last_error_;
  bool logged_failure_ = false;
  ThrottledLog rejections_;
};

}  // namespace vt::daemon::hub
