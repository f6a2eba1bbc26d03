#include "daemon/uplink/outbox_publisher.h"

#include <poll.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace vt::daemon::uplink {

std::string ResultsTopic(const std::string& site_id, const std::string& unit_id) {
  return "vtherapist/" + site_id + "/" + unit_id + "/results";
}

OutboxPublisher::OutboxPublisher(SessionStore* store, PublisherOptions options)
    : store_(store), options_(std::move(options)) {
  options_.max_inflight = std::max(1, options_.max_inflight);
  backoff_s_ = options_.reconnect_min_s;
}

void OutboxPublisher::Log(const std::string& line) {
  std::fprintf(stderr, "vtherapist-uplink: %s\n", line.c_str());
}

void OutboxPublisher::Fail(double now_s, const std::string& why) {
  client_.reset();
  connected_ = false;
  inflight_.clear();
  last_published_seq_ = 0;  // everything not acknowledged goes again, from the oldest
  ++connection_failures_;
  // The first failure and each change of reason are logged; a broker down for days is not a line
  // per retry.
  if (!logged_failure_ || why != last_error_) Log(why + "; retrying");
  logged_failure_ = true;
  last_error_ = why;
  next_attempt_s_ = now_s + backoff_s_;
  backoff_s_ = std::min(options_.reconnect_max_s, backoff_s_ * 2);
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
  callbacks.acknowledged = [this](int mid) {
    const auto found = inflight_.find(mid);
    if (found == inflight_.end()) return;
    acknowledged_rows_.push_back(found->second);
    inflight_.erase(found);
    ++acknowledged_;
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

void OutboxPublisher::DeleteAcknowledged() {
  if (acknowledged_rows_.empty()) return;
  auto deleted = store_->DeleteFromOutbox(acknowledged_rows_);
  if (!deleted) {
    // Kept for the next turn (the service may hold the lock for a moment).
    last_error_ = deleted.error().Message();
    return;
  }
  acknowledged_rows_.clear();
}

void OutboxPublisher::PublishMore() {
  const int room = options_.max_inflight - static_cast<int>(inflight_.size());
  if (room <= 0) return;
  auto rows = store_->OutboxAfter(last_published_seq_, room);
  if (!rows) {
    last_error_ = rows.error().Message();
    return;
  }
  for (const OutboxRow& row : *rows) {
    auto mid = client_->Publish(options_.topic, row.entry.payload);
    if (!mid) {
      last_error_ = mid.error().Message();
      return;  // the connection is going; Step notices
    }
    inflight_[*mid] = row.seq;
    last_published_seq_ = row.seq;
    ++published_;
  }
}

void OutboxPublisher::Step(double now_s, int timeout_ms) {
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
    DeleteAcknowledged();  // what was acknowledged before the loss is still sent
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
  }
  DeleteAcknowledged();
  PublishMore();
}

void OutboxPublisher::Stop() {
  if (!client_) return;
  DeleteAcknowledged();
  client_->Disconnect();
  (void)client_->Loop(100);
  client_.reset();
  connected_ = false;
}

}  // namespace vt::daemon::uplink
