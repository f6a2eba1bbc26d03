#include "daemon/hub/result_ingest.h"

#include <poll.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace vt::daemon::hub {
namespace {

// Rejected messages logged, at most, per minute (the rest are counted).
constexpr int kRejectionLinesPerMinute = 20;

// Receipts go with QoS 0 (BENCHMARKS.md, "The fleet at scale"). With QoS 1 they shared the
// connection's flow control with the stream they answer: the broker let a hub have 20
// unacknowledged at a time and, busy with the units' traffic, acknowledged them far more slowly
// than the hub stored (2 hubs, 300 units: 120 receipts had reached their units after 30 s, while
// the hubs stored all 36,000 resources in 43 s; at the end one hub still held 18,774 of its
// 37,626). Late receipts made the units offer their rows again, and each duplicate queued one
// more receipt behind them. QoS 1 bought nothing here: a receipt lost on the way (the hub's or the
// unit's connection, the broker killed) is made good by the unit, which offers its row again and
// is answered "duplicate"; and the broker still queues a receipt for a unit that is away
// (config/mosquitto/vtherapist.conf: queue_qos0_messages).
constexpr int kReceiptQos = 0;

}  // namespace

std::string SharedResultsSubscription(const std::string& share_group) {
  return "$share/" + share_group + "/vtherapist/+/+/results";
}

ResultIngest::ResultIngest(IngestOptions options)
    : options_(std::move(options)),
      rejections_("vtherapist-hub: rejected: ", kRejectionLinesPerMinute, 60.0) {
  options_.mqtt.mqtt5 = true;
  options_.mqtt.acknowledge_after_callback = true;
  backoff_s_ = options_.reconnect_min_s;
}

void ResultIngest::LogChange(const std::string& line) {
  std::fprintf(stderr, "vtherapist-hub: %s\n", line.c_str());
}

void ResultIngest::FailConnection(double now_s, const std::string& why) {
  if (client_) client_->Abandon();
  client_.reset();
  connected_ = subscribed_ = false;
  ++counts_.connection_failures;
  // The first failure and each change of reason are logged; a broker away for a day is not a
  // line per retry.
  if (!logged_failure_ || why != last_error_) LogChange(why + "; retrying");
  logged_failure_ = true;
  last_error_ = why;
  next_attempt_s_ = now_s + backoff_s_;
  backoff_s_ = std::min(options_.reconnect_max_s, backoff_s_ * 2);
}

void ResultIngest::FailDatabase(double now_s, const std::string& why) {
  database_.reset();
  if (client_) client_->Abandon();
  client_.reset();
  connected_ = subscribed_ = false;
  if (!logged_failure_ || why != last_error_) LogChange(why + "; retrying");
  logged_failure_ = true;
  last_error_ = why;
  next_attempt_s_ = now_s + backoff_s_;
  backoff_s_ = std::min(options_.reconnect_max_s, backoff_s_ * 2);
}

void ResultIngest::SendReceipt(std::string_view topic, uplink::ReceiptOutcome outcome,
                               const std::string& resource_id) {
  auto results = ParseResultsTopic(topic);
  // A topic that names no unit has nobody to tell (the broker's ACL lets no unit publish one).
  if (!results || resource_id.empty()) return;
  // Written after this message's PUBACK on the same connection; a receipt lost with the
  // connection is made good by the unit, which offers the row again (uplink/outbox_publisher.h).
  if (client_->Publish(uplink::ReceiptsTopic(results->site, results->unit),
                       uplink::ReceiptText({outcome, resource_id}), kReceiptQos)) {
    ++counts_.receipts;
  }
}

void ResultIngest::OnMessage(std::string_view topic, std::string_view payload) {
  // After a failed store in this same read, nothing is acknowledged and the client is dropped:
  // the rest of the read comes again too.
  if (client_->acknowledgements_withheld()) return;
  ++counts_.received;
  auto message =
      ParseResultMessage(topic, payload, options_.max_message_bytes, options_.schema.get());
  if (!message) {
    Reject(topic, payload, RejectedResourceId(payload, options_.max_message_bytes),
           message.error().Message());
    return;
  }
  auto stored = database_->Store(*message, options_.mqtt.client_id);
  if (!stored) {
    ++counts_.database_failures;
    store_error_ = stored.error().Message();
    client_->WithholdAcknowledgements();
    return;
  }
  switch (*stored) {
    case StoreOutcome::kStored:
      ++counts_.stored;
      SendReceipt(topic, uplink::ReceiptOutcome::kStored, message->id);
      break;
    case StoreOutcome::kDuplicate:
      ++counts_.duplicates;
      SendReceipt(topic, uplink::ReceiptOutcome::kDuplicate, message->id);
      break;
    case StoreOutcome::kRefused:
      Reject(topic, payload, message->id,
             std::string(topic) + ": " + message->resource_type + " " + message->id +
                 ": PostgreSQL refused its data");
      break;
  }
}

void ResultIngest::Reject(std::string_view topic, std::string_view payload,
                          const std::string& resource_id, const std::string& reason) {
  const std::string digest = uplink::MessageDigest(payload);
  auto kept =
      database_->Quarantine(topic, payload, digest, resource_id, reason, options_.mqtt.client_id);
  if (!kept) {
    ++counts_.database_failures;
    store_error_ = kept.error().Message();
    client_->WithholdAcknowledgements();
    return;
  }
  ++counts_.rejected;
  if (*kept) ++counts_.quarantined;
  rejections_.Log(now_s_, reason);
  // Sending it again cannot make it good: the unit may let it go, found by its id or, when that
  // cannot be read, by the digest of what it sent. A readable id may still not be its row's (a
  // damaged payload), so the digest follows it (uplink/receipt.h).
  if (resource_id.empty()) {
    SendReceipt(topic, uplink::ReceiptOutcome::kUnreadable, digest);
  } else {
    SendReceipt(topic, uplink::ReceiptOutcome::kRejected, resource_id);
    SendReceipt(topic, uplink::ReceiptOutcome::kRejectedMessage, digest);
  }
}

void ResultIngest::TryConnect(double now_s) {
  uplink::MqttClient::Callbacks callbacks;
  callbacks.connected = [this](int code, std::string_view text) {
    if (code == 0) {
      connected_ = true;
      return;
    }
    last_error_ = "the broker refused the connection: " + std::string(text);
  };
  callbacks.disconnected = [this](int) { connected_ = subscribed_ = false; };
  // For a QoS 0 message libmosquitto calls this once it is written.
  callbacks.acknowledged = [this](int) { ++counts_.receipts_sent; };
  callbacks.subscribed = [this](int granted_qos) {
    subscribed_ = granted_qos <= 2;
    subscription_refused_ = !subscribed_;
  };
  callbacks.message = [this](std::string_view topic, std::string_view payload) {
    OnMessage(topic, payload);
  };
  auto client = uplink::MqttClient::Create(options_.mqtt, std::move(callbacks));
  if (!client) {
    FailConnection(now_s, client.error().Message());
    return;
  }
  client_ = std::move(*client);
  subscription_refused_ = false;
  if (auto connected = client_->Connect(); !connected) {
    FailConnection(now_s, connected.error().Message());
    return;
  }
  next_attempt_s_ = now_s + options_.reconnect_max_s;  // the CONNACK must come before this
}

void ResultIngest::Step(double now_s, int timeout_ms) {
  now_s_ = now_s;
  if (!database_ || !client_) {
    if (now_s < next_attempt_s_) {
      poll(nullptr, 0, timeout_ms);
      return;
    }
  }
  if (!database_) {
    auto database = ResourceDatabase::Open(options_.conninfo);
    if (!database) {
      FailDatabase(now_s, database.error().Message());
      return;
    }
    database_.emplace(std::move(*database));
    LogChange("storing into the " + database_->name());
  }
  if (!client_) {
    TryConnect(now_s);
    if (!client_) return;
  }
  const bool was_connected = connected_;
  const bool was_subscribed = subscribed_;
  auto looped = client_->Loop(timeout_ms);
  if (client_->acknowledgements_withheld()) {
    FailDatabase(now_s, store_error_ + " (kept unacknowledged for the broker to send again)");
    return;
  }
  if (!looped) {
    FailConnection(now_s, was_connected
                              ? looped.error().Message()
                              : (last_error_.empty() ? looped.error().Message() : last_error_));
    return;
  }
  if (!connected_) {
    if (now_s >= next_attempt_s_) FailConnection(now_s, "no answer to CONNECT from the broker");
    return;
  }
  if (!was_connected) {
    const std::string pattern = SharedResultsSubscription(options_.share_group);
    if (auto subscribing = client_->Subscribe(pattern); !subscribing) {
      FailConnection(now_s, subscribing.error().Message());
      return;
    }
    next_attempt_s_ = now_s + options_.reconnect_max_s;  // the SUBACK must come before this
  }
  if (subscription_refused_) {
    FailConnection(now_s, "the broker refused the subscription " +
                              SharedResultsSubscription(options_.share_group) +
                              " (its ACL must let user \"hub\" read vtherapist/#)");
    return;
  }
  if (subscribed_ && !was_subscribed) {
    LogChange("subscribed to " + SharedResultsSubscription(options_.share_group) + " at " +
              options_.mqtt.host + ":" + std::to_string(options_.mqtt.port) + " as " +
              options_.mqtt.client_id);
    backoff_s_ = options_.reconnect_min_s;
    logged_failure_ = false;
  }
  if (!subscribed_ && now_s >= next_attempt_s_) {
    FailConnection(now_s, "no answer to SUBSCRIBE from the broker");
  }
}

void ResultIngest::Stop() {
  if (!client_) return;
  if (!client_->acknowledgements_withheld()) {
    client_->Disconnect();
    (void)client_->Loop(100);
  }
  client_->Abandon();
  client_.reset();
  connected_ = subscribed_ = false;
}

}  // namespace vt::daemon::hub
