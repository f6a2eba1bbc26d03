// The uplink's work (issue #23): the outbox's rows (daemon/store/outbox.h) published in order on
// the unit's topic with QoS 1, each row deleted only once the clinic's hub has sent its receipt
// (receipt.h), which it does after its database has committed the resource. The broker's PUBACK
// only opens the window for the next rows: a broker killed before it delivered what it had
// acknowledged loses that (Mosquitto saves its persistence now and then), so the rows stay until
// the receipt. Offline, rows wait in the outbox (the service keeps writing them); on
// reconnection they drain from the oldest.
//
// After a lost connection the client is dropped and a new one made: libmosquitto would resend its
// in-flight messages itself, but then what it holds and what the outbox holds could disagree.
// Instead every row not yet acknowledged by the broker is published again from the outbox, in
// order: a row whose PUBACK was lost arrives twice, which the receiver's resource ids make
// harmless (at-least-once; the hub stores a resource id once). A row the broker acknowledged
// whose receipt does not come is offered again when the hub is seen to be past it (a receipt for
// a row published later has come, later by more than that row waited: ReceiptOrderSlackS), or,
// while no receipt comes at all (the hub away, or the broker lost them), as a probe: one row (the
// one waiting longest since it was sent), after `receipt_wait_s`, then at doubling intervals up
// to an hour, so a hub away for a day is not sent the outbox again and again. The probe's receipt
// shows the hub back, and past the rows sent before it when the probe went on a new connection
// (the broker restarted); on the same connection its receipt may be its first copy's, which
// proves nothing of the others, so those go again once a row first sent after them is receipted,
// or as further probes, which follow each other as fast as the hub answers them while it answers
// within receipt_wait_s (one at a time, each a row that has waited receipt_wait_s): after a broker
// restart, what a unit sent before a hub subscribed again is dropped (Mosquitto does not restore
// shared subscriptions), and at one probe per receipt_wait_s 65 such rows took half an hour.
//
// Single-threaded: the caller's loop calls Step. Never throws; failures are logged (throttled)
// and retried with a backoff.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "daemon/store/session_store.h"
#include "daemon/uplink/mqtt_client.h"

namespace vt::daemon::uplink {

struct PublisherOptions {
  MqttSettings mqtt;
  // "vtherapist/<site>/<unit>/results", and the unit's receipts topic (receipt.h).
  std::string topic;
  std::string receipts_topic;
  // Rows published and not yet acknowledged by the broker, at most, >= 1.
  int max_inflight = 20;
  // Seconds without any receipt before the oldest row without one is offered again (> 0).
  double receipt_wait_s = 30.0;
  // Seconds before the first reconnection, doubled after each failure up to the maximum.
  double reconnect_min_s = 1.0;
  double reconnect_max_s = 60.0;
};

// The topic of a unit's results: vtherapist/<site_id>/<unit_id>/results.
std::string ResultsTopic(const std::string& site_id, const std::string& unit_id);

// Two hubs sharing the stream each keep their own order, so a receipt may come before the
// receipt of a row published earlier: a row is taken as lost only when it was published longer
// before a receipted one than that one waited for its receipt since its first send, and at least
// this long, seconds.
// (A fixed second was not enough: with a day's backlog each hub's queue at the broker is minutes
// deep, the two queues' positions differ by seconds, and every row of the slower hub was offered
// again, which made its queue deeper still; BENCHMARKS.md, "The fleet at scale".)
inline constexpr double kReceiptOrderSlackS = 1.0;

// How much earlier than the row receipted at `now_s` a row without a receipt must have been
// published to be offered again: how long the receipted row waited since it was first sent (a
// row offered again may be answered by its first copy's receipt, which would look quick from
// the second send) or since the connection it was sent again on began, whichever is later, at
// least kReceiptOrderSlackS.
inline double ReceiptOrderSlackS(double now_s, double waiting_since_s) {
  const double waited_s = now_s - waiting_since_s;
  return waited_s > kReceiptOrderSlackS ? waited_s : kReceiptOrderSlackS;
}
// The longest interval between two probes while no receipt comes, seconds.
inline constexpr double kMaxProbeIntervalS = 3600.0;

class OutboxPublisher {
 public:
  // `store` must outlive the publisher and is used only by it meanwhile.
  OutboxPublisher(SessionStore* store, PublisherOptions options);

  // One turn at `now_s` (any monotonic seconds): connects when due, runs the network for up to
  // `timeout_ms` (sleeps that long while there is nothing to do), deletes the acknowledged rows
  // and publishes more.
  void Step(double now_s, int timeout_ms);
  // Disconnects cleanly (rows not acknowledged stay in the outbox).
  void Stop();

  bool connected() const { return connected_; }
  // Rows published on this connection that the broker has not acknowledged yet.
  size_t inflight() const { return inflight_.size(); }
  // Publishes (each offer again counted), the broker's acknowledgements, the hub's receipts
  // (rejections among them), and offers again of rows whose receipt did not come.
  int64_t published() const { return published_; }
  int64_t acknowledged() const { return acknowledged_; }
  int64_t receipts() const { return receipts_; }
  int64_t rejected() const { return rejected_; }
  int64_t offered_again() const { return offered_again_; }
  // Rows published by this process that have no receipt yet.
  size_t unconfirmed() const { return unconfirmed_.size(); }
  int64_t connection_failures() const { return connection_failures_; }
  // The last failure's message (connection, TLS, refusal, store), empty when none yet.
  const std::string& last_error() const { return last_error_; }

 private:
  // A row published by this process without a receipt yet: on this connection awaiting the
  // broker's PUBACK (`mid` != 0), or acknowledged by the broker (`mid` == 0). `published_s`: its
  // latest publish; `first_published_s`: its first (ReceiptOrderSlackS).
  struct Unconfirmed {
    std::string resource_id;
    std::string digest;  // MessageDigest of its payload, the key of a receipt KeyedByDigest
    int mid = 0;
    double published_s = 0;
    double first_published_s = -1;
  };

  void TryConnect(double now_s);
  // Drops the client after a failure `why`; the next try comes after the backoff.
  void Fail(double now_s, const std::string& why);
  void OnAcknowledged(int mid);
  void OnReceipt(std::string_view payload);
  void DeleteReceipted();
  // Publishes row `seq` (read again from the outbox) if it is still there; false when the
  // connection failed.
  bool Offer(int64_t seq, bool again);
  // Offers again what is due (OfferAgain), then new rows, within the window.
  void PublishMore();
  // The rows whose receipt is overdue: those the hub is past, and the probe.
  void OfferAgain();
  // Forgets row `seq` (its receipt came, or it left the outbox).
  void Forget(int64_t seq);
  void Log(const std::string& line);

  SessionStore* store_;
  PublisherOptions options_;
  std::unique_ptr<MqttClient> client_;
  bool connected_ = false;
  bool subscribed_ = false;
  double now_s_ = 0;
  double next_attempt_s_ = -1e300;
  double backoff_s_ = 0;
  // mid -> the row's seq, of rows published on this connection and not yet acknowledged.
  std::map<int, int64_t> inflight_;
  // seq -> row, of every row published by this process without a receipt.
  std::map<int64_t, Unconfirmed> unconfirmed_;
  // Resource id -> seq, and payload digest -> seq, to find a receipt's row.
  std::map<std::string, int64_t> seq_of_;
  std::map<std::string, int64_t> seq_of_digest_;
  // (published_s, seq) of the rows the broker has acknowledged, oldest first: the candidates for
  // another offer.
  std::set<std::pair<double, int64_t>> acknowledged_by_time_;
  // Rows due for another offer, by seq.
  std::set<int64_t> offer_again_;
  // Rows receipted and not yet deleted.
  std::vector<int64_t> receipted_rows_;
  // Receipts for rows this process has not published yet (a restarted uplink gets those the
  // broker kept for it): such a row is deleted when the scan of the outbox reaches it, not sent
  // again. Kept only until the scan has reached the outbox's end. Resource ids and, for
  // receipts KeyedByDigest, payload digests.
  std::set<std::string> early_receipts_;
  bool scanned_to_end_ = false;
  // The newest row looked at on this connection; new rows are published after it.
  int64_t last_published_seq_ = 0;
  double last_receipt_s_ = 0;
  // When the current connection was made (ReceiptOrderSlackS's wait starts no earlier).
  double connected_since_s_ = 0;
  double next_probe_s_ = 0;
  double probe_interval_s_ = 0;
  // The row offered as the latest probe (0: none), and whether its receipt came within
  // receipt_wait_s: then the next overdue row goes as a probe at once (OfferAgain).
  int64_t probe_seq_ = 0;
  bool probe_answered_ = false;
  int64_t published_ = 0;
  int64_t acknowledged_ = 0;
  int64_t receipts_ = 0;
  int64_t rejected_ = 0;
  int64_t offered_again_ = 0;
  int64_t connection_failures_ = 0;
  std::string last_error_;
  bool logged_failure_ = false;
  bool logged_probe_ = false;
};

}  // namespace vt::daemon::uplink
