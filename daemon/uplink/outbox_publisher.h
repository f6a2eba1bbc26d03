// The uplink's work (issue #23): the outbox's rows (daemon/store/outbox.h) published in order on
// the unit's topic with QoS 1, each row deleted only after the broker's PUBACK for it. Offline,
// rows wait in the outbox (the service keeps writing them); on reconnection they drain from the
// oldest.
//
// After a lost connection the client is dropped and a new one made: libmosquitto would resend its
// in-flight messages itself, but then what it holds and what the outbox holds could disagree.
// Instead every row not yet acknowledged is published again from the outbox, in order: a row
// whose PUBACK was lost arrives twice, which the receiver's resource ids make harmless
// (at-least-once; the hub stores a resource id once).
//
// Single-threaded: the caller's loop calls Step. Never throws; failures are logged (throttled)
// and retried with a backoff.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "daemon/store/session_store.h"
#include "daemon/uplink/mqtt_client.h"

namespace vt::daemon::uplink {

struct PublisherOptions {
  MqttSettings mqtt;
  // "vtherapist/<site>/<unit>/results".
  std::string topic;
  // Rows published and not yet acknowledged, at most, >= 1.
  int max_inflight = 20;
  // Seconds before the first reconnection, doubled after each failure up to the maximum.
  double reconnect_min_s = 1.0;
  double reconnect_max_s = 60.0;
};

// The topic of a unit's results: vtherapist/<site_id>/<unit_id>/results.
std::string ResultsTopic(const std::string& site_id, const std::string& unit_id);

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
  size_t inflight() const { return inflight_.size(); }
  int64_t published() const { return published_; }
  int64_t acknowledged() const { return acknowledged_; }
  int64_t connection_failures() const { return connection_failures_; }
  // The last failure's message (connection, TLS, refusal, store), empty when none yet.
  const std::string& last_error() const { return last_error_; }

 private:
  void TryConnect(double now_s);
  // Drops the client after a failure `why`; the next try comes after the backoff.
  void Fail(double now_s, const std::string& why);
  void DeleteAcknowledged();
  void PublishMore();
  void Log(const std::string& line);

  SessionStore* store_;
  PublisherOptions options_;
  std::unique_ptr<MqttClient> client_;
  bool connected_ = false;
  double next_attempt_s_ = -1e300;
  double backoff_s_ = 0;
  // mid -> the row's seq, of rows published on this connection and not yet acknowledged.
  std::map<int, int64_t> inflight_;
  // Rows acknowledged and not yet deleted.
  std::vector<int64_t> acknowledged_rows_;
  // The newest row published on this connection; the next publish starts after it.
  int64_t last_published_seq_ = 0;
  int64_t published_ = 0;
  int64_t acknowledged_ = 0;
  int64_t connection_failures_ = 0;
  std::string last_error_;
  bool logged_failure_ = false;
};

}  // namespace vt::daemon::uplink
