#include "daemon/uplink/mqtt_client.h"

#include <mosquitto.h>
#include <mqtt_protocol.h>
#include <poll.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

namespace vt::daemon::uplink {
namespace {

// libmosquitto's process-wide set-up (OpenSSL's included), once; never undone, since clients may
// live until exit.
void InitOnce() {
  static const bool initialised = [] {
    mosquitto_lib_init();
    return true;
  }();
  (void)initialised;
}

MqttClient* Self(void* obj) { return static_cast<MqttClient*>(obj); }

}  // namespace

MqttClient::MqttClient(MqttSettings settings, Callbacks callbacks)
    : settings_(std::move(settings)), callbacks_(std::move(callbacks)), handle_(nullptr, nullptr) {}

MqttClient::~MqttClient() = default;

Error MqttClient::MosquittoError(std::string_view what, int rc) const {
  // For MOSQ_ERR_ERRNO, mosquitto_strerror is errno's text already.
  std::string reason = std::string(what) + ": " + mosquitto_strerror(rc);
  // A broker that refuses this client's certificate ends the handshake; libmosquitto calls that
  // a protocol error.
  if (rc == MOSQ_ERR_PROTOCOL || rc == MOSQ_ERR_TLS) {
    reason +=
        " (TLS: the broker may have refused this unit's certificate, or its own is not "
        "signed by " +
        settings_.ca_file + ")";
  }
  return Error{"mqtts://" + settings_.host + ":" + std::to_string(settings_.port), 0, reason};
}

Result<std::unique_ptr<MqttClient>> MqttClient::Create(const MqttSettings& settings,
                                                       Callbacks callbacks) {
  InitOnce();
  // libmosquitto says only "invalid input" for a file it cannot open: say which.
  for (const std::string* file : {&settings.ca_file, &settings.cert_file, &settings.key_file}) {
    if (!std::ifstream(*file)) return Error{*file, 0, "cannot be read (uplink TLS file)"};
  }
  std::unique_ptr<MqttClient> client(new MqttClient(settings, std::move(callbacks)));
  mosquitto* raw = mosquitto_new(settings.client_id.c_str(), /*clean_session=*/false, client.get());
  if (raw == nullptr) {
    return Error{
        "", 0,
        "cannot make an MQTT client \"" + settings.client_id + "\": " + std::strerror(errno)};
  }
  client->handle_ = {raw, mosquitto_destroy};
  mosquitto_int_option(raw, MOSQ_OPT_PROTOCOL_VERSION,
                       settings.mqtt5 ? MQTT_PROTOCOL_V5 : MQTT_PROTOCOL_V311);
  // Threaded mode only defers writes to the loop (mqtt_client.h says why); no thread is started.
  if (settings.acknowledge_after_callback) mosquitto_threaded_set(raw, true);
  if (int rc = mosquitto_tls_set(raw, settings.ca_file.c_str(), nullptr, settings.cert_file.c_str(),
                                 settings.key_file.c_str(), nullptr);
      rc != MOSQ_ERR_SUCCESS) {
    return client->MosquittoError("cannot use the TLS files " + settings.cert_file + ", " +
                                      settings.key_file + " and " + settings.ca_file,
                                  rc);
  }
  // The broker's certificate must chain to the CA and name the host.
  if (int rc = mosquitto_tls_opts_set(raw, /*SSL_VERIFY_PEER=*/1, nullptr, nullptr);
      rc != MOSQ_ERR_SUCCESS) {
    return client->MosquittoError("cannot require the broker's certificate", rc);
  }
  mosquitto_connect_callback_set(raw, [](mosquitto*, void* obj, int code) {
    MqttClient* self = Self(obj);
    const auto& on = self->callbacks_.connected;
    // MQTT 5 answers with a reason code, 3.1.1 with a CONNACK return code: two tables.
    if (on)
      on(code,
         self->settings_.mqtt5 ? mosquitto_reason_string(code) : mosquitto_connack_string(code));
  });
  mosquitto_disconnect_callback_set(raw, [](mosquitto*, void* obj, int code) {
    const auto& on = Self(obj)->callbacks_.disconnected;
    if (on) on(code);
  });
  mosquitto_publish_callback_set(raw, [](mosquitto*, void* obj, int mid) {
    const auto& on = Self(obj)->callbacks_.acknowledged;
    if (on) on(mid);
  });
  mosquitto_subscribe_callback_set(raw,
                                   [](mosquitto*, void* obj, int, int count, const int* granted) {
                                     const auto& on = Self(obj)->callbacks_.subscribed;
                                     if (on) on(count > 0 ? granted[0] : 128);
                                   });
  mosquitto_message_callback_set(raw, [](mosquitto*, void* obj, const mosquitto_message* m) {
    const auto& on = Self(obj)->callbacks_.message;
    if (on) {
      on(m->topic, std::string_view(static_cast<const char*>(m->payload),
                                    static_cast<size_t>(m->payloadlen)));
    }
  });
  return client;
}

Status MqttClient::Connect() {
  int rc = MOSQ_ERR_SUCCESS;
  if (settings_.mqtt5) {
    mosquitto_property* properties = nullptr;
    rc = mosquitto_property_add_int32(&properties, MQTT_PROP_SESSION_EXPIRY_INTERVAL,
                                      settings_.session_expiry_s);
    if (rc == MOSQ_ERR_SUCCESS) {
      rc = mosquitto_connect_bind_v5(handle_.get(), settings_.host.c_str(), settings_.port,
                                     settings_.keepalive_s, nullptr, properties);
    }
    mosquitto_property_free_all(&properties);
  } else {
    rc = mosquitto_connect(handle_.get(), settings_.host.c_str(), settings_.port,
                           settings_.keepalive_s);
  }
  if (rc != MOSQ_ERR_SUCCESS) return MosquittoError("cannot connect", rc);
  return {};
}

Status MqttClient::LoopReadThenWrite(int timeout_ms) {
  mosquitto* m = handle_.get();
  if (withheld_) return MosquittoError("acknowledgements withheld", MOSQ_ERR_CONN_LOST);
  pollfd socket{mosquitto_socket(m), POLLIN, 0};
  if (socket.fd < 0) return MosquittoError("connection lost", MOSQ_ERR_NO_CONN);
  if (mosquitto_want_write(m)) socket.events |= POLLOUT;
  if (poll(&socket, 1, timeout_ms) < 0 && errno != EINTR) {
    return MosquittoError("connection lost", MOSQ_ERR_ERRNO);
  }
  if ((socket.revents & (POLLIN | POLLERR | POLLHUP)) != 0) {
    // Reads every packet that came (TLS records buffered included), calling `message` for each;
    // each one's PUBACK is queued, not written.
    if (int rc = mosquitto_loop_read(m, 1); rc != MOSQ_ERR_SUCCESS) {
      return MosquittoError("connection lost", rc);
    }
  }
  if (withheld_) return {};  // the caller abandons the client; nothing queued leaves
  if (mosquitto_want_write(m)) {
    if (int rc = mosquitto_loop_write(m, 1); rc != MOSQ_ERR_SUCCESS) {
      return MosquittoError("connection lost", rc);
    }
  }
  // Keep-alive: PINGREQ when due (written next turn), and a broker that stopped answering.
  if (int rc = mosquitto_loop_misc(m); rc != MOSQ_ERR_SUCCESS) {
    return MosquittoError("connection lost", rc);
  }
  return {};
}

Status MqttClient::Loop(int timeout_ms) {
  if (!handle_) return MosquittoError("connection abandoned", MOSQ_ERR_NO_CONN);
  if (settings_.acknowledge_after_callback) return LoopReadThenWrite(timeout_ms);
  const int rc = mosquitto_loop(handle_.get(), timeout_ms, 1);
  if (rc != MOSQ_ERR_SUCCESS) return MosquittoError("connection lost", rc);
  return {};
}

Result<int> MqttClient::Publish(const std::string& topic, std::string_view payload, int qos) {
  int mid = 0;
  const int rc = mosquitto_publish(handle_.get(), &mid, topic.c_str(),
                                   static_cast<int>(payload.size()), payload.data(), qos,
                                   /*retain=*/false);
  if (rc != MOSQ_ERR_SUCCESS) return MosquittoError("cannot publish on " + topic, rc);
  return mid;
}

Status MqttClient::Subscribe(const std::string& pattern) {
  const int rc = mosquitto_subscribe(handle_.get(), nullptr, pattern.c_str(), /*qos=*/1);
  if (rc != MOSQ_ERR_SUCCESS) return MosquittoError("cannot subscribe to " + pattern, rc);
  return {};
}

void MqttClient::Disconnect() { mosquitto_disconnect(handle_.get()); }

// mosquitto_destroy closes the socket and frees the queued packets without writing them.
void MqttClient::Abandon() { handle_.reset(); }

}  // namespace vt::daemon::uplink
