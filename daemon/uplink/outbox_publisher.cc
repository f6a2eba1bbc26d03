#include "daemon/uplink/outbox_publisher.h"

#include <poll.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "daemon/uplink/receipt.h"

namespace vt::daemon::uplink {

std::string ResultsTopic(const std::string& site_id, const std::string& unit_id) {
  return "vtherapist/" + site_id + "/" + unit_id + "/results";
}

OutboxPublisher::OutboxPublisher(SessionStore* store, PublisherOptions options)
    : store_(store), options_(std::move(options)) {
  options_.max_inflight = std::max(1, options_.max_inflight);
  backoff_s_ = options_.reconnect_min_s;
  probe_interval_s_ = options_.receipt_wait_s;
}

void OutboxPublisher::Log(const std::string& line) {
  std::fprintf(stderr, "vtherapist-uplink: %s\n", line.c_str());
}

void OutboxPublisher::Fail(double now_s, const std::string& why) {
  client_.reset();
  connected_ = subscribed_ = false;
  // What the broker had not acknowledged goes again, in order, from the oldest; what it had
  // acknowledged waits for its receipt.
  for (const auto& [mid, seq] : inflight_) {
    const auto row = unconfirmed_.find(seq);
    if (row == unconfirmed_.end()) continue;
    seq_of_.erase(row->second.resource_id);
    seq_of_digest_.erase(row->second.digest);
    unconfirmed_.erase(row);
    offer_again_.erase(seq);
  }
  inflight_.clear();
  last_published_seq_ = 0;
  scanned_to_end_ = false;
  probe_seq_ = 0;
  probe_answered_ = false;
  ++connection_failures_;
  // The first failure and each change of reason are logged; a broker down for days is not a line
  // per retry.
  if (!logged_failure_ || why != last_error_) Log(why + "; retrying");
  logged_failure_ = true;
  last_error_ = why;
  next_attempt_s_ = now_s + backoff_s_;
  backoff_s_ = std::min(options_.reconnect_max_s, backoff_s_ * 2);
}

void OutboxPublisher::OnAcknowledged(int mid) {
  const auto found = inflight_.find(mid);
  if (found == inflight_.end()) return;
  const int64_t seq = found->second;
  inflight_.erase(found);
  ++acknowledged_;
  const auto row = unconfirmed_.find(seq);
  if (row == unconfirmed_.end()) return;  // its receipt came first
  row->second.mid = 0;
  acknowledged_by_time_.insert({row->second.published_s, seq});
}

void OutboxPublisher::OnReceipt(std::string_view payload) {
  const std::optional<Receipt> receipt = ParseReceipt(payload);
  if (!receipt) return;
  const bool by_digest = KeyedByDigest(receipt->outcome);
  const std::map<std::string, int64_t>& rows = by_digest ? seq_of_digest_ : seq_of_;
  const auto found = rows.find(receipt->resource_id);
  if (found == rows.end()) {
    // A row of an earlier process, not reached yet by this one's scan: deleted when it is.
    constexpr size_t kMaxEarlyReceipts = 100000;
    if (!scanned_to_end_ && early_receipts_.size() < kMaxEarlyReceipts) {
      early_receipts_.insert(receipt->resource_id);
    }
    return;
  }
  const int64_t seq = found->second;
  const double published_s = unconfirmed_.at(seq).published_s;
  const double first_published_s = unconfirmed_.at(seq).first_published_s;
  if (receipt->outcome != ReceiptOutcome::kStored &&
      receipt->outcome != ReceiptOutcome::kDuplicate) {
    ++rejected_;
    const Unconfirmed& row = unconfirmed_.at(seq);
    // A "rejected-message" that finds its row came after a "rejected <id>" that did not: the
    // message named an id that is not its row's.
    const char* why = receipt->outcome == ReceiptOutcome::kUnreadable
                          ? " (it could not read its id)"
                      : receipt->outcome == ReceiptOutcome::kRejectedMessage
                          ? " (the message it got named another id)"
                          : "";
    Log("the hub refused " + row.resource_id + why +
        " for good; it leaves the outbox (the hub quarantines it and the unit's own records keep "
        "it)");
  }
  ++receipts_;
  receipted_rows_.push_back(seq);
  Forget(seq);
  if (seq == probe_seq_) {
    // Answered within receipt_wait_s: the hub's queue is short, so the rows that have waited
    // longer were dropped, not queued (a slow answer, a day's backlog at the hub, chains nothing).
    probe_seq_ = 0;
    probe_answered_ = now_s_ - published_s < options_.receipt_wait_s;
  }
  last_receipt_s_ = now_s_;
  probe_interval_s_ = options_.receipt_wait_s;
  next_probe_s_ = 0;
  logged_probe_ = false;
  // The hub is past every row published well before this one: those without a receipt were lost
  // on the way (a broker that died holding them, or dropped them over its queue limit).
  // Counted from the row's first send, or from this connection's start for a row first sent on
  // an earlier one: after a reconnection (a broker restarted) nothing the earlier connections
  // left at the broker is sure to come, so a receipt on the new one may show the hub past it.
  const double slack_s =
      ReceiptOrderSlackS(now_s_, std::max(first_published_s, connected_since_s_));
  while (!acknowledged_by_time_.empty() &&
         acknowledged_by_time_.begin()->first < published_s - slack_s) {
    offer_again_.insert(acknowledged_by_time_.begin()->second);
    acknowledged_by_time_.erase(acknowledged_by_time_.begin());
  }
}

void OutboxPublisher::Forget(int64_t seq) {
  const auto row = unconfirmed_.find(seq);
  if (row == unconfirmed_.end()) return;
  if (row->second.mid != 0) inflight_.erase(row->second.mid);
  acknowledged_by_time_.erase({row->second.published_s, seq});
  seq_of_.erase(row->second.resource_id);
  seq_of_digest_.erase(row->second.digest);
  offer_again_.erase(seq);
  unconfirmed_.erase(row);
}

void OutboxPublisher::TryConnect(double now_s) {
  MqttClient::Callbacks callbacks;
  callbacks.connected = [this](int code, std::string_view text) {
    if (code == 0) {
      connected_ = true;
      return;
    }
    last_error_ = "the broker refused the connection: " + std::string(text);
  };
  callbacks.disconnected = [this](int) { connected_ = false; };
  callbacks.acknowledged = [this](int mid) { OnAcknowledged(mid); };
  callbacks.subscribed = [this](int granted_qos) {
    subscribed_ = granted_qos <= 2;
    if (!subscribed_) {
      Log("the broker refused the subscription to " + options_.receipts_topic +
          ": no receipt can come, so no row leaves the outbox (its ACL must let the unit read "
          "it: pattern read vtherapist/+/%u/receipts)");
    }
  };
  callbacks.message = [this](std::string_view topic, std::string_view payload) {
    if (topic == options_.receipts_topic) OnReceipt(payload);
  };
  auto client = MqttClient::Create(options_.mqtt, std::move(callbacks));
  if (!client) {
    Fail(now_s, client.error().Message());
    return;
  }
  client_ = std::move(*client);
  if (auto connected = client_->Connect(); !connected) {
    Fail(now_s, connected.error().Message());
    return;
  }
  next_attempt_s_ = now_s + options_.reconnect_max_s;  // the CONNACK must come before this
}

void OutboxPublisher::DeleteReceipted() {
  if (receipted_rows_.empty()) return;
  auto deleted = store_->DeleteFromOutbox(receipted_rows_);
  if (!deleted) {
    // Kept for the next turn (the service may hold the lock for a moment).
    last_error_ = deleted.error().Message();
    return;
  }
  receipted_rows_.clear();
}

bool OutboxPublisher::Offer(int64_t seq, bool again) {
  auto rows = store_->OutboxAfter(seq - 1, 1);
  if (!rows) {
    last_error_ = rows.error().Message();
    return true;  // tried again on the next turn
  }
  if (rows->empty() || rows->front().seq != seq) {
    Forget(seq);  // no longer in the outbox
    return true;
  }
  const OutboxRow& row = rows->front();
  auto mid = client_->Publish(options_.topic, row.entry.payload);
  if (!mid) {
    last_error_ = mid.error().Message();
    return false;  // the connection is going; Step notices
  }
  Unconfirmed& unconfirmed = unconfirmed_[seq];
  acknowledged_by_time_.erase({unconfirmed.published_s, seq});
  unconfirmed.resource_id = row.entry.resource_id;
  unconfirmed.digest = MessageDigest(row.entry.payload);
  unconfirmed.mid = *mid;
  unconfirmed.published_s = now_s_;
  if (unconfirmed.first_published_s < 0) unconfirmed.first_published_s = now_s_;
  seq_of_[row.entry.resource_id] = seq;
  seq_of_digest_[unconfirmed.digest] = seq;
  inflight_[*mid] = seq;
  ++published_;
  if (again) ++offered_again_;
  return true;
}

void OutboxPublisher::OfferAgain() {
  // While no receipt comes at all, one row is offered again, as a probe: its receipt shows the
  // hub back, and past the rows sent before it. Once a probe is answered quickly (OnReceipt), the
  // next row that has waited receipt_wait_s goes at once, one at a time: the hub is there with a
  // short queue, so such a row was dropped (a broker restarted before the hub subscribed again),
  // and the rows come back at the hub's pace, not one per receipt_wait_s.
  const bool chained = probe_answered_;
  if (offer_again_.empty() && !acknowledged_by_time_.empty() &&
      (chained ||
       (now_s_ - last_receipt_s_ >= options_.receipt_wait_s && now_s_ >= next_probe_s_)) &&
      now_s_ - acknowledged_by_time_.begin()->first >= options_.receipt_wait_s) {
    const int64_t oldest = acknowledged_by_time_.begin()->second;
    acknowledged_by_time_.erase(acknowledged_by_time_.begin());
    offer_again_.insert(oldest);
    probe_seq_ = oldest;
    probe_answered_ = false;
    if (!chained && !logged_probe_) {
      Log("no receipt from the hub for " +
          std::to_string(static_cast<int>(now_s_ - last_receipt_s_)) + " s; offering one of the " +
          std::to_string(unconfirmed_.size()) + " unconfirmed rows again");
      logged_probe_ = true;
    }
    if (!chained) {
      next_probe_s_ = now_s_ + probe_interval_s_;
      probe_interval_s_ = std::min(kMaxProbeIntervalS, probe_interval_s_ * 2);
    }
  }
  while (!offer_again_.empty() && static_cast<int>(inflight_.size()) < options_.max_inflight) {
    const int64_t seq = *offer_again_.begin();
    offer_again_.erase(offer_again_.begin());
    if (!Offer(seq, /*again=*/true)) return;
  }
}

void OutboxPublisher::PublishMore() {
  OfferAgain();
  // New rows: those this process has not published (or whose publish the broker never
  // acknowledged), oldest first.
  constexpr int kRowsPerRead = 200;
  while (static_cast<int>(inflight_.size()) < options_.max_inflight && client_) {
    auto rows = store_->OutboxAfter(last_published_seq_, kRowsPerRead);
    if (!rows) {
      last_error_ = rows.error().Message();
      return;
    }
    if (rows->empty()) {
      scanned_to_end_ = true;  // every receipt from now on is for a row this process sent
      early_receipts_.clear();
      return;
    }
    for (const OutboxRow& row : *rows) {
      if (static_cast<int>(inflight_.size()) >= options_.max_inflight) return;
      last_published_seq_ = row.seq;
      if (unconfirmed_.count(row.seq) != 0) continue;  // the broker has it; its receipt is due
      if (early_receipts_.erase(row.entry.resource_id) != 0 ||
          (!early_receipts_.empty() && early_receipts_.erase(MessageDigest(row.entry.payload)))) {
        receipted_rows_.push_back(row.seq);
        ++receipts_;
        continue;
      }
      if (!Offer(row.seq, /*again=*/false)) return;
    }
  }
}

void OutboxPublisher::Step(double now_s, int timeout_ms) {
  now_s_ = now_s;
  if (!client_) {
    if (now_s < next_attempt_s_) {
      poll(nullptr, 0, timeout_ms);
      return;
    }
    TryConnect(now_s);
    if (!client_) return;
  }
  const bool was_connected = connected_;
  if (auto looped = client_->Loop(timeout_ms); !looped) {
    DeleteReceipted();  // what was receipted before the loss is still deleted
    Fail(now_s, was_connected ? looped.error().Message()
                              : (last_error_.empty() ? looped.error().Message() : last_error_));
    return;
  }
  if (!connected_) {
    if (now_s >= next_attempt_s_) Fail(now_s, "no answer to CONNECT from the broker");
    return;
  }
  if (!was_connected) {
    Log("connected to " + options_.mqtt.host + ":" + std::to_string(options_.mqtt.port) + " as " +
        options_.mqtt.client_id + ", publishing on " + options_.topic);
    backoff_s_ = options_.reconnect_min_s;
    logged_failure_ = false;
    // The receipts come on the unit's persistent session, queued while it was away.
    if (auto subscribing = client_->Subscribe(options_.receipts_topic); !subscribing) {
      Fail(now_s, subscribing.error().Message());
      return;
    }
    // Counted from now: a unit that was offline did not miss receipts it could not get.
    last_receipt_s_ = std::max(last_receipt_s_, now_s);
    connected_since_s_ = now_s;
  }
  DeleteReceipted();
  PublishMore();
}

void OutboxPublisher::Stop() {
  if (!client_) return;
  DeleteReceipted();
  client_->Disconnect();
  (void)client_->Loop(100);
  client_.reset();
  connected_ = false;
}

}  // namespace vt::daemon::uplink
