// vtherapist-uplink: sends the unit's results to the clinic's broker (issue #23; DESIGN.md: the
// uplink is its own program, so the loop's process never opens a network socket):
//   vtherapist-uplink [--config FILE] [--db PATH] [--exit-when-empty]
// Reads [uplink] of the unit's configuration (config/uplink_config.h) and publishes the session
// database's outbox (daemon/uplink/outbox_publisher.h) until SIGTERM or SIGINT. With [uplink]
// disabled it says so and exits 0. Exit statuses follow sysexits: 64 usage, 78 a bad
// configuration, 73 the database cannot be opened.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>

#include "base/monotonic_seconds.h"
#include "config/uplink_config.h"
#include "daemon/store/session_store.h"
#include "daemon/uplink/certificate_name.h"
#include "daemon/uplink/outbox_publisher.h"
#include "daemon/uplink/receipt.h"

namespace {

constexpr int kExitUsage = 64;
constexpr int kExitCantCreate = 73;
constexpr int kExitConfig = 78;

volatile std::sig_atomic_t stop_signal = 0;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vtherapist-uplink: sends the unit's results to the clinic's MQTT broker"};
  std::string config_path = "/etc/vtherapist/vtherapist.toml";
  std::string db_path = "/var/lib/vtherapist/sessions.db";
  bool exit_when_empty = false;
  app.add_option("--config", config_path,
                 "the unit's configuration, whose [uplink] is read (default "
                 "/etc/vtherapist/vtherapist.toml)");
  app.add_option("--db", db_path,
                 "the session database whose outbox is sent (default "
                 "/var/lib/vtherapist/sessions.db)");
  app.add_flag("--exit-when-empty", exit_when_empty,
               "stop once the outbox is empty, every row receipted by the hub (tests, a manual "
               "drain)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }

  std::vector<vt::Error> errors;
  auto config = vt::config::LoadUplinkConfig(config_path, &errors);
  if (!config) {
    for (const vt::Error& error : errors) {
      std::fprintf(stderr, "vtherapist-uplink: %s\n", error.Message().c_str());
    }
    return kExitConfig;
  }
  if (!config->enabled) {
    std::fprintf(stderr, "vtherapist-uplink: [uplink] is not enabled in %s; nothing to send\n",
                 config_path.c_str());
    return 0;
  }
  // The broker takes the certificate's CN as this client's name and acknowledges, then drops, a
  // publish its ACL denies: a certificate of another unit would lose every row sent.
  auto name = vt::daemon::uplink::CertificateCommonName(config->cert_file);
  if (!name) {
    std::fprintf(stderr, "vtherapist-uplink: %s\n", name.error().Message().c_str());
    return kExitConfig;
  }
  if (*name != config->unit_id) {
    std::fprintf(
        stderr,
        "vtherapist-uplink: %s: the certificate is for \"%s\", not this unit (uplink.unit_id "
        "\"%s\" in %s)\n",
        config->cert_file.c_str(), name->c_str(), config->unit_id.c_str(), config_path.c_str());
    return kExitConfig;
  }
  auto store = vt::daemon::SessionStore::Open(db_path);
  if (!store) {
    std::fprintf(stderr, "vtherapist-uplink: %s\n", store.error().Message().c_str());
    return kExitCantCreate;
  }

  vt::daemon::uplink::PublisherOptions options;
  options.mqtt = {config->broker_host, config->broker_port,
                  config->keepalive_s, "vtherapist-" + config->site_id + "-" + config->unit_id,
                  config->ca_file,     config->cert_file,
                  config->key_file};
  options.topic = vt::daemon::uplink::ResultsTopic(config->site_id, config->unit_id);
  options.receipts_topic = vt::daemon::uplink::ReceiptsTopic(config->site_id, config->unit_id);
  options.max_inflight = config->max_inflight;
  options.receipt_wait_s = config->receipt_wait_s;
  vt::daemon::uplink::OutboxPublisher publisher(&*store, options);

  struct sigaction action {};
  action.sa_handler = [](int signal) { stop_signal = signal; };
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  // A broker that dies while a write is under way must be an error to handle (reconnect and
  // offer again), not the end of the process, as in vtherapist-hub.
  signal(SIGPIPE, SIG_IGN);
  while (stop_signal == 0) {
    publisher.Step(vt::MonotonicSeconds(), 100);
    if (exit_when_empty && publisher.connected() && publisher.inflight() == 0) {
      auto counts = store->Outbox();
      if (counts && counts->pending == 0) break;
    }
  }
  publisher.Stop();
  std::fprintf(stderr,
               "vtherapist-uplink: stopping; %lld published (%lld offered again), %lld "
               "acknowledged by the broker, %lld receipted by the hub (%lld refused)\n",
               static_cast<long long>(publisher.published()),
               static_cast<long long>(publisher.offered_again()),
               static_cast<long long>(publisher.acknowledged()),
               static_cast<long long>(publisher.receipts()),
               static_cast<long long>(publisher.rejected()));
  return 0;
}
