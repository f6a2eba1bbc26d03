// vtherapist-hub: the clinic's end of the units' results (issue #23; DESIGN.md: the hub is its own
// program with its own unit):
//   vtherapist-hub [--config FILE] [--exit-when-idle SECONDS]
// Reads config/hub.toml's keys (config/hub_config.h) and HL7's FHIR R4 schema ([fhir] schema),
// subscribes to every unit's results with the hubs' shared subscription and stores each checked
// resource into PostgreSQL (daemon/hub/result_ingest.h) until SIGTERM or SIGINT. Exit statuses
// follow sysexits: 64 usage, 78 a bad configuration (a certificate that is not the hub's, a schema
// that cannot be read); a broker or database that is away is not an exit: both are retried
// inside.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>

#include "base/monotonic_seconds.h"
#include "config/hub_config.h"
#include "daemon/hub/fhir_schema.h"
#include "daemon/hub/result_ingest.h"
#include "daemon/uplink/certificate_name.h"

namespace {

constexpr int kExitUsage = 64;
constexpr int kExitConfig = 78;
// The certificate's CN the broker's ACL gives every unit's results to (config/mosquitto/acl).
constexpr const char* kHubIdentity = "hub";

volatile std::sig_atomic_t stop_signal = 0;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vtherapist-hub: stores the units' results from the clinic's broker in PostgreSQL"};
  std::string config_path = "/etc/vtherapist/hub.toml";
  double exit_when_idle_s = 0;
  app.add_option("--config", config_path,
                 "the hub's configuration (default /etc/vtherapist/hub.toml)");
  app.add_option("--exit-when-idle", exit_when_idle_s,
                 "stop once subscribed and nothing has arrived for this many seconds (tests, the "
                 "fleet demonstration; default: never)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }

  std::vector<vt::Error> errors;
  auto config = vt::config::LoadHubConfig(config_path, &errors);
  if (!config) {
    for (const vt::Error& error : errors) {
      std::fprintf(stderr, "vtherapist-hub: %s\n", error.Message().c_str());
    }
    return kExitConfig;
  }
  // The broker takes the certificate's CN as the user name; any other name reads nothing (the
  // ACL), and the hub would wait for messages that never come.
  auto name = vt::daemon::uplink::CertificateCommonName(config->cert_file);
  if (!name) {
    std::fprintf(stderr, "vtherapist-hub: %s\n", name.error().Message().c_str());
    return kExitConfig;
  }
  if (*name != kHubIdentity) {
    std::fprintf(stderr,
                 "vtherapist-hub: %s: the certificate is for \"%s\", not \"%s\" (broker.cert_file "
                 "in %s; the broker's ACL lets only \"%s\" read the units' results)\n",
                 config->cert_file.c_str(), name->c_str(), kHubIdentity, config_path.c_str(),
                 kHubIdentity);
    return kExitConfig;
  }

  // HL7's FHIR R4 schema, read once: every resource is checked against it.
  auto schema = vt::daemon::hub::FhirSchema::Load(config->fhir_schema);
  if (!schema) {
    std::fprintf(stderr, "vtherapist-hub: %s (fhir.schema in %s)\n",
                 schema.error().Message().c_str(), config_path.c_str());
    return kExitConfig;
  }

  vt::daemon::hub::IngestOptions options;
  options.schema = std::move(*schema);
  options.mqtt.host = config->broker_host;
  options.mqtt.port = config->broker_port;
  options.mqtt.keepalive_s = config->keepalive_s;
  options.mqtt.client_id = config->client_id;
  options.mqtt.ca_file = config->ca_file;
  options.mqtt.cert_file = config->cert_file;
  options.mqtt.key_file = config->key_file;
  options.mqtt.session_expiry_s = static_cast<uint32_t>(config->session_expiry_s);
  options.share_group = config->share_group;
  options.conninfo = config->database_conninfo;
  options.max_message_bytes = static_cast<size_t>(config->max_message_bytes);
  vt::daemon::hub::ResultIngest ingest(options);

  struct sigaction action {};
  action.sa_handler = [](int signal) { stop_signal = signal; };
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  // A broker that closes the TLS connection while a write is under way must be an error to
  // handle, not the end of the process.
  signal(SIGPIPE, SIG_IGN);
  double last_activity_s = vt::MonotonicSeconds();
  int64_t last_received = 0;
  while (stop_signal == 0) {
    const double now_s = vt::MonotonicSeconds();
    ingest.Step(now_s, 100);
    if (ingest.counts().received != last_received || !ingest.subscribed()) {
      last_received = ingest.counts().received;
      last_activity_s = now_s;
    }
    if (exit_when_idle_s > 0 && now_s - last_activity_s >= exit_when_idle_s) break;
  }
  ingest.Stop();
  const vt::daemon::hub::IngestCounts& c = ingest.counts();
  std::fprintf(stderr,
               "vtherapist-hub: stopping; %lld received, %lld stored, %lld duplicates, %lld "
               "rejected (%lld new to the quarantine), %lld database failures, %lld receipts "
               "(%lld written to the broker)\n",
               static_cast<long long>(c.received), static_cast<long long>(c.stored),
               static_cast<long long>(c.duplicates), static_cast<long long>(c.rejected),
               static_cast<long long>(c.quarantined), static_cast<long long>(c.database_failures),
               static_cast<long long>(c.receipts), static_cast<long long>(c.receipts_sent));
  return 0;
}
