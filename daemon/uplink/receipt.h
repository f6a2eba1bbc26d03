// The clinic's receipt for a unit's result (issue #23: nothing lost). The broker's PUBACK says only
// that the broker holds a message; Mosquitto keeps what it has not yet delivered in memory and
// saves it now and then, so a broker killed in between loses it. So the hub, once it has
// committed a resource (or refused it for good), publishes a receipt on the unit's receipts topic,
// and the unit's uplink deletes the row only then (outbox_publisher.h).
//
// Topic: vtherapist/<site>/<unit>/receipts (config/mosquitto/acl: the hub writes every unit's, a
// unit reads only its own). Payload: "<outcome> <key>", outcome "stored", "duplicate" or
// "rejected" (the hub can never store it; the unit stops sending it) with the resource's id, or
// "unreadable" with MessageDigest of the message: a message whose resource id cannot be read
// (not JSON, no id) is rejected too, and the unit finds its row by the digest of what it sent.
// A rejected message whose id can be read is answered twice: "rejected <id>", then
// "rejected-message <digest>", since the id it carries may not be its row's (a damaged payload
// naming another id): the unit finds its row by what it sent, as for "unreadable".
// Either way a rejected message is kept in the hub's quarantine (daemon/hub/resource_database.h)
// and in the unit's own records, so letting it go loses nothing, and offering it again forever
// (it could never become good) is what the receipt prevents.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace vt::daemon::uplink {

enum class ReceiptOutcome { kStored, kDuplicate, kRejected, kUnreadable, kRejectedMessage };

// Whether the receipt's key is the message's MessageDigest (else its resource id).
inline bool KeyedByDigest(ReceiptOutcome outcome) {
  return outcome == ReceiptOutcome::kUnreadable || outcome == ReceiptOutcome::kRejectedMessage;
}

struct Receipt {
  ReceiptOutcome outcome = ReceiptOutcome::kStored;
  // The resource's id, 1..64 of [A-Za-z0-9.-] (FHIR's id); for kUnreadable and
  // kRejectedMessage the message's MessageDigest.
  std::string resource_id;
};

// SHA-256 of `payload` as 64 lowercase hex digits: the key of an "unreadable" receipt.
std::string MessageDigest(std::string_view payload);

// "vtherapist/<site>/<unit>/receipts".
std::string ReceiptsTopic(const std::string& site_id, const std::string& unit_id);

// "stored obs-...".
std::string ReceiptText(const Receipt& receipt);

// The receipt in `payload`, or nullopt when it is not one (another outcome, an id that is not a
// FHIR id, anything after it).
std::optional<Receipt> ParseReceipt(std::string_view payload);

}  // namespace vt::daemon::uplink
