// One connection to an MQTT broker through libmosquitto (Debian's libmosquitto-dev): TLS with a
// client certificate, MQTT 3.1.1 or 5, a persistent session (clean_session false, so the broker
// keeps the session across reconnects of the same client id). The libmosquitto handle is owned here
// (STYLE.md, libgpiod: C handles in std::unique_ptr with a deleter) and never leaks out; its
// callbacks become std::functions called from Loop, on the caller's thread. A client is made for
// one connection: after a loss the caller makes a new one (outbox_publisher.h says why).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "base/result.h"

struct mosquitto;

namespace vt::daemon::uplink {

// The broker and this end of the TLS connection.
struct MqttSettings {
  std::string host;
  int port = 8883;
  int keepalive_s = 60;
  // The stable client id of the persistent session.
  std::string client_id;
  // PEM files: the CA that signed the broker's certificate (its name is checked against `host`),
  // this client's certificate and its key.
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  // MQTT 5 instead of 3.1.1 (the hub: shared subscriptions are MQTT 5's). An MQTT 5 session
  // ends with its connection unless CONNECT asks for an expiry: `session_expiry_s` is that
  // (0xFFFFFFFF: never), so a hub that is away keeps its queue and its unacknowledged messages.
  bool mqtt5 = false;
  uint32_t session_expiry_s = 0;
  // A received QoS 1 message's PUBACK leaves only after the `message` callback has returned, so
  // a process killed inside it (a hub's database transaction) gets the message again from its
  // persistent session. libmosquitto 2.0 queues the PUBACK before it calls the callback and,
  // single-threaded, writes it at once (eclipse-mosquitto/mosquitto#2884); in its threaded mode
  // queued packets wait for a write, and Loop then reads (callbacks), and writes only when no
  // callback called WithholdAcknowledgements.
  bool acknowledge_after_callback = false;
};

class MqttClient {
 public:
  // Called from Loop: the broker's CONNACK (0: accepted; else MQTT's refusal code, with its
  // text), the connection's end (0: asked for), a QoS 1 message's PUBACK (its mid), a SUBACK
  // (the QoS granted, 0..2; 128 and above: refused, as the ACL does), and a message on a
  // subscribed topic.
  struct Callbacks {
    std::function<void(int code, std::string_view text)> connected;
    std::function<void(int code)> disconnected;
    std::function<void(int mid)> acknowledged;
    std::function<void(int granted_qos)> subscribed;
    std::function<void(std::string_view topic, std::string_view payload)> message;
  };

  // A client with `settings`' identity and TLS files, not yet connected. Errors: a TLS file that
  // cannot be read (named), or libmosquitto refusing the settings.
  static Result<std::unique_ptr<MqttClient>> Create(const MqttSettings& settings,
                                                    Callbacks callbacks);
  ~MqttClient();
  MqttClient(const MqttClient&) = delete;
  MqttClient& operator=(const MqttClient&) = delete;

  // Opens the TCP connection, completes the TLS handshake and sends CONNECT; blocks for that
  // (seconds at most on a network that answers). The broker's answer comes through Loop. Errors
  // name the broker and the cause (connection refused, a certificate the other side refused).
  Status Connect();
  // Network I/O for up to `timeout_ms`, calling the callbacks. An error once the connection is
  // lost or was never made.
  Status Loop(int timeout_ms);
  // From inside the `message` callback (acknowledge_after_callback only): this message could not
  // be kept, so nothing queued may be written, its PUBACK included. Loop returns without writing
  // and the caller must Abandon the client; the broker delivers the message again.
  void WithholdAcknowledgements() { withheld_ = true; }
  bool acknowledgements_withheld() const { return withheld_; }
  // Sends `payload` on `topic` with QoS 1 (or `qos`, 0..2); returns its mid, which
  // `acknowledged` names later (for QoS 0: once it is written).
  Result<int> Publish(const std::string& topic, std::string_view payload, int qos = 1);
  // Subscribes to `pattern` with QoS 1 (the tests' subscriber, the hub).
  Status Subscribe(const std::string& pattern);
  // Sends DISCONNECT.
  void Disconnect();
  // Closes the connection at once, sending nothing more: with acknowledge_after_callback, the
  // acknowledgements of messages the callback could not keep (a database that failed) never
  // leave, and the broker delivers those messages again. The client cannot be used afterwards.
  void Abandon();

  const MqttSettings& settings() const { return settings_; }

 private:
  MqttClient(MqttSettings settings, Callbacks callbacks);
  Error MosquittoError(std::string_view what, int rc) const;

  // Loop for acknowledge_after_callback: the read and the write as two steps.
  Status LoopReadThenWrite(int timeout_ms);

  MqttSettings settings_;
  Callbacks callbacks_;
  bool withheld_ = false;
  std::unique_ptr<mosquitto, void (*)(mosquitto*)> handle_;
};

}  // namespace vt::daemon::uplink
