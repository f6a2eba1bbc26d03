// The fleet at scale (issue #23, BENCHMARKS.md "The fleet at scale"): N simulated units publish a
// day of results each over loopback to the real Mosquitto (the shipped configuration: TLS, a
// client certificate per unit, the ACL) and one or two real vtherapist-hubs sharing the
// subscription store them into a real PostgreSQL; the time until every resource is receipted
// (the hub sends a receipt after its commit) gives the ingest rate, /proc the memory.
//
//   fleet_scale [--units 10,100,1000] [--hubs 1,2] [--sessions 12] [--limit-s 900]
//
// `--limit-s`: seconds after the first publish before a run that has not every receipt fails.
//
// A unit's day is a real one: vtherapistd on the virtual clock runs `--sessions` sessions two
// hours apart once (tests/hub/test_unit.h), and each simulated unit's resources are that day's
// records encoded with the unit's own identity by the fleet's outbox encoder (daemon/fleet), so
// their ids, pseudonyms and sizes are those a unit writes. Each unit publishes them as
// vtherapist-uplink does, through the uplink's MQTT client (daemon/uplink/mqtt_client.h): its
// certificate and client id, QoS 1 on its results topic, at most 20 unacknowledged (the default
// max_inflight), and its receipts topic subscribed. What it leaves out is the unit's SQLite
// outbox (read and delete per row), which the uplink's own tests and the fault tests exercise.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "daemon/fleet/fhir_outbox_encoder.h"
#include "daemon/store/session_store.h"
#include "daemon/uplink/mqtt_client.h"
#include "daemon/uplink/outbox_publisher.h"
#include "daemon/uplink/receipt.h"
#include "hub/test_postgres.h"
#include "hub/test_programs.h"
#include "hub/test_unit.h"
#include "test_support.h"
#include "unit_certificates.h"
#include "uplink/test_broker.h"

namespace vt::bench {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxInflight = 20;  // config/uplink_config.h's default
constexpr int kUnitsPerWorker = 200;
constexpr double kReceiptWaitS = 30;  // [uplink] receipt_wait_s's default
constexpr char kDatabase[] = "vtherapist";
constexpr double kReportEveryS = 30;  // a worker's progress line

double Now() { return test::SteadySeconds(); }

std::vector<int> NumberList(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::atoi(item.c_str()));
  return out;
}

// The peak resident memory of process `pid` (VmHWM), MiB; 0 when it cannot be read.
double PeakRssMib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0;
}

// One unit's day in the outbox's order: each session's ServiceRequests at its start, its
// Observations, its Encounter at its end (daemon/store/outbox.h).
struct DayRecords {
  struct Session {
    daemon::StoredSession session;
    std::vector<daemon::Stored<daemon::ExerciseRecord>> exercises;
    std::vector<std::vector<daemon::Stored<daemon::RepetitionRecord>>> repetitions;
    std::vector<daemon::Stored<daemon::EventRecord>> events;
  };
  std::vector<Session> sessions;
};

Result<DayRecords> ReadDay(const std::string& db) {
  auto store = daemon::SessionStore::OpenReadOnly(db);
  if (!store) return store.error();
  DayRecords day;
  const std::vector<daemon::StoredSession> sessions = store->Sessions().value();
  for (const daemon::StoredSession& session : sessions) {
    DayRecords::Session s{
        session, store->Exercises(session.id).value(), {}, store->Events(session.id).value()};
    for (const auto& exercise : s.exercises)
      s.repetitions.push_back(store->Repetitions(exercise.id).value());
    day.sessions.push_back(std::move(s));
  }
  return day;
}

// A simulated unit's day: its outbox rows' resource ids and payloads, oldest first.
struct Day {
  std::vector<std::string> ids;
  std::vector<std::string> payloads;
  size_t size() const { return payloads.size(); }
};

Day EncodeDay(const DayRecords& day, const daemon::fleet::FleetIdentity& unit) {
  const daemon::fleet::FhirOutboxEncoder encoder(unit);
  Day out;
  const auto add = [&](std::vector<daemon::OutboxEntry> entries) {
    for (daemon::OutboxEntry& entry : entries) {
      out.ids.push_back(std::move(entry.resource_id));
      out.payloads.push_back(std::move(entry.payload));
    }
  };
  for (const DayRecords::Session& s : day.sessions) {
    for (const auto& exercise : s.exercises) add(encoder.ExerciseBegun(s.session, exercise));
    for (size_t e = 0; e < s.exercises.size(); ++e) {
      for (const auto& repetition : s.repetitions[e]) {
        add(encoder.RepetitionAdded(s.session, s.exercises[e], repetition));
      }
    }
    if (s.session.end) add(encoder.SessionEnded(s.session, s.events));
  }
  return out;
}

// A simulated unit: its client and where it is in its day.
// A simulated unit: its client and where it is in its day. Rows are offered again by the
// uplink's rules (daemon/uplink/outbox_publisher.h): once a receipt shows the hub past a row
// published more than ReceiptOrderSlackS earlier, and, while no receipt comes, one row as a
// probe after receipt_wait_s at doubling intervals, the next at once (a row that has waited
// receipt_wait_s) while the probes are answered within receipt_wait_s.
struct Unit {
  std::string id;
  std::unique_ptr<daemon::uplink::MqttClient> client;
  std::string topic;
  const Day* day = nullptr;
  std::unordered_map<std::string, size_t> index_of;
  std::vector<double> published_s;        // each row's latest publish; -1 before the first
  std::vector<double> first_published_s;  // each row's first publish; -1 before it
  std::vector<bool> receipted;
  std::deque<size_t> again;  // rows to offer again
  size_t next = 0;           // the next row never published
  size_t oldest = 0;         // every row before it is receipted
  int inflight = 0;
  size_t receipts = 0;
  size_t offered_again = 0;
  size_t late_receipts =
      0;                    // receipts for rows receipted already (a re-offer's, or its original's)
  size_t order_offers = 0;  // rows queued again because a later row's receipt came first
  size_t probes = 0;
  size_t chained_probes = 0;  // of the probes, those sent at once after a quick answer
  size_t probe_row = SIZE_MAX;
  bool probe_answered = false;
  double last_receipt_s = 0;
  double next_probe_s = 0;
  double probe_interval_s = kReceiptWaitS;
  bool connected = false;
  bool subscribing = false;
  bool subscribed = false;

  void OnReceipt(std::string_view payload, double now_s) {
    const auto receipt = daemon::uplink::ParseReceipt(payload);
    if (!receipt) return;
    const auto found = index_of.find(receipt->resource_id);
    if (found == index_of.end()) return;
    if (receipted[found->second]) {
      ++late_receipts;
      return;
    }
    const size_t row = found->second;
    receipted[row] = true;
    ++receipts;
    if (row == probe_row) {
      probe_row = SIZE_MAX;
      probe_answered = now_s - published_s[row] < kReceiptWaitS;
    }
    last_receipt_s = now_s;
    probe_interval_s = kReceiptWaitS;
    next_probe_s = 0;
    while (oldest < next && receipted[oldest]) ++oldest;
    const double slack_s = daemon::uplink::ReceiptOrderSlackS(now_s, first_published_s[row]);
    for (size_t r = oldest; r < next; ++r) {
      if (!receipted[r] && published_s[r] >= 0 && published_s[r] < published_s[row] - slack_s) {
        again.push_back(r);
        ++order_offers;
        published_s[r] = now_s;  // not queued twice before it goes
      }
    }
  }
  void Probe(double now_s) {
    const bool chained = probe_answered;
    if (!again.empty() || oldest >= next ||
        (!chained && (now_s - last_receipt_s < kReceiptWaitS || now_s < next_probe_s)) ||
        now_s - published_s[oldest] < kReceiptWaitS) {
      return;
    }
    again.push_back(oldest);
    ++probes;
    probe_row = oldest;
    probe_answered = false;
    if (chained) {
      ++chained_probes;
      return;
    }
    next_probe_s = now_s + probe_interval_s;
    probe_interval_s = std::min(daemon::uplink::kMaxProbeIntervalS, probe_interval_s * 2);
  }
};

struct RunResult {
  int units = 0;
  int hubs = 0;
  size_t resources = 0;
  double connect_s = 0;
  double ingest_s = 0;
  double broker_mib = 0;
  std::vector<double> hub_mib;
  bool ok = false;
};

// A worker's progress on stderr: what has been receipted, and what the re-offer rules cost
// (rows offered again, by which rule, and receipts that came for rows receipted already).
void Report(const std::vector<Unit>& fleet, int first, int last, double elapsed_s, size_t receipted,
            size_t resources) {
  size_t again = 0, order = 0, probes = 0, chained = 0, late = 0, waiting = 0;
  for (const Unit& unit : fleet) {
    again += unit.offered_again;
    order += unit.order_offers;
    probes += unit.probes;
    chained += unit.chained_probes;
    late += unit.late_receipts;
    waiting += unit.next - unit.receipts;
  }
  std::fprintf(stderr,
               "fleet_scale: units %d-%d at %.0f s: %zu of %zu receipted, %zu published without "
               "a receipt; %zu offered again (%zu by the order rule, %zu probes, %zu of them "
               "chained), %zu late receipts\n",
               first, last - 1, elapsed_s, receipted, resources, waiting, again, order, probes,
               chained, late);
}

// A worker's part of the fleet, units [first, last): connects them, says so on `ready_fd`, waits
// for the go on `go_fd`, publishes each unit's day and returns once every resource is receipted.
bool PublishSlice(const fs::path& run_dir, int port, const std::string& ca,
                  const std::vector<std::string>& names, const std::vector<Day>& days, int first,
                  int last, int ready_fd, int go_fd, double limit_s) {
  std::vector<Unit> fleet(static_cast<size_t>(last - first));
  size_t resources = 0;
  for (int i = first; i < last; ++i) {
    Unit& unit = fleet[static_cast<size_t>(i - first)];
    unit.id = names[static_cast<size_t>(i)];
    unit.topic = daemon::uplink::ResultsTopic("clinic", unit.id);
    unit.day = &days[static_cast<size_t>(i)];
    resources += unit.day->size();
    for (size_t r = 0; r < unit.day->size(); ++r) unit.index_of[unit.day->ids[r]] = r;
    unit.published_s.assign(unit.day->size(), -1.0);
    unit.first_published_s.assign(unit.day->size(), -1.0);
    unit.receipted.assign(unit.day->size(), false);
    daemon::uplink::MqttClient::Callbacks callbacks;
    callbacks.connected = [&unit](int code, std::string_view) { unit.connected = code == 0; };
    callbacks.acknowledged = [&unit](int) { --unit.inflight; };
    callbacks.subscribed = [&unit](int granted_qos) { unit.subscribed = granted_qos <= 2; };
    callbacks.message = [&unit](std::string_view, std::string_view payload) {
      unit.OnReceipt(payload, Now());
    };
    // The uplink's settings (daemon/vtherapist_uplink/main.cc): its client id and keepalive.
    auto client = daemon::uplink::MqttClient::Create(
        {"localhost", port, 60, "vtherapist-clinic-" + unit.id, ca,
         (run_dir / (unit.id + ".pem")).string(), (run_dir / (unit.id + ".key")).string()},
        std::move(callbacks));
    if (!client) {
      std::fprintf(stderr, "fleet_scale: %s\n", client.error().Message().c_str());
      return false;
    }
    unit.client = std::move(*client);
    if (auto connected = unit.client->Connect(); !connected) {
      std::fprintf(stderr, "fleet_scale: %s\n", connected.error().Message().c_str());
      return false;
    }
  }
  const auto loop = [](Unit& unit) {
    if (auto looped = unit.client->Loop(0); !looped) {
      std::fprintf(stderr, "fleet_scale: %s: %s\n", unit.id.c_str(),
                   looped.error().Message().c_str());
      return false;
    }
    return true;
  };
  // CONNACKs, then the receipts subscriptions and their SUBACKs.
  const double connect_start = Now();
  for (bool all = false; !all;) {
    all = true;
    for (Unit& unit : fleet) {
      if (!loop(unit)) return false;
      if (unit.connected && !unit.subscribing) {
        if (!unit.client->Subscribe(daemon::uplink::ReceiptsTopic("clinic", unit.id))) {
          return false;
        }
        unit.subscribing = true;
      }
      all = all && unit.subscribed;
    }
    if (Now() - connect_start > 300) {
      std::fprintf(stderr, "fleet_scale: not every unit connected and subscribed in 300 s\n");
      return false;
    }
  }
  char byte = 'R';
  if (write(ready_fd, &byte, 1) != 1 || read(go_fd, &byte, 1) != 1 || byte != 'G') return false;
  const double start = Now();
  double next_report_s = start + kReportEveryS;
  for (Unit& unit : fleet) unit.last_receipt_s = start;
  for (size_t receipted = 0; receipted < resources;) {
    receipted = 0;
    bool busy = false;
    const double now_s = Now();
    for (Unit& unit : fleet) {
      unit.Probe(now_s);
      while (unit.inflight < kMaxInflight &&
             (!unit.again.empty() || unit.next < unit.day->size())) {
        size_t row = unit.next;
        if (!unit.again.empty()) {
          row = unit.again.front();
          unit.again.pop_front();
          if (unit.receipted[row]) continue;
          ++unit.offered_again;
        } else {
          ++unit.next;
        }
        if (!unit.client->Publish(unit.topic, unit.day->payloads[row])) return false;
        unit.published_s[row] = now_s;
        if (unit.first_published_s[row] < 0) unit.first_published_s[row] = now_s;
        ++unit.inflight;
        busy = true;
      }
      const size_t before = unit.receipts;
      if (!loop(unit)) return false;
      busy = busy || unit.receipts != before;
      receipted += unit.receipts;
    }
    // Idle units wait as an uplink does (its Step sleeps in poll), not spin: the broker, the hubs
    // and PostgreSQL share these cores.
    if (!busy) usleep(2000);
    const bool over = Now() - start > limit_s;
    if (over || Now() >= next_report_s || receipted >= resources) {
      Report(fleet, first, last, Now() - start, receipted, resources);
      next_report_s += kReportEveryS;
    }
    if (over) {
      std::fprintf(stderr, "fleet_scale: %zu of %zu receipted after %.0f s\n", receipted, resources,
                   limit_s);
      return false;
    }
  }
  for (Unit& unit : fleet) unit.client->Disconnect();
  for (Unit& unit : fleet) (void)unit.client->Loop(10);
  return true;
}

// One run: a fresh broker, database and hubs; `units` units publish `days` (unit i the i-th).
RunResult Run(const fs::path& dir, int units, int hubs, const std::vector<Day>& days,
              double limit_s) {
  RunResult result;
  result.units = units;
  result.hubs = hubs;
  test::TestBroker broker;
  test::TestPostgres postgres;
  const fs::path run_dir = dir / ("run-" + std::to_string(units) + "-" + std::to_string(hubs));
  fs::create_directories(run_dir);
  // The test helpers record their failures through gtest; a bench says which step it was.
  const auto failed = [&](const char* step) {
    std::fprintf(stderr, "fleet_scale: %s failed (under %s)\n", step, run_dir.c_str());
    return result;
  };
  if (!broker.Prepare(run_dir)) return failed("the broker's certificates");
  if (!postgres.Start(run_dir) || !postgres.CreateDatabase(kDatabase)) {
    return failed("PostgreSQL");
  }
  std::vector<std::string> names;
  for (int i = 0; i < units; ++i) names.push_back("u" + std::to_string(i));
  const double certs_start = Now();
  if (auto made = MakeUnitCertificates(run_dir, broker.Ca(), (run_dir / "ca.key").string(), names);
      !made) {
    std::fprintf(stderr, "fleet_scale: %s\n", made.error().Message().c_str());
    return result;
  }
  std::fprintf(stderr, "fleet_scale: %d certificates in %.1f s\n", units, Now() - certs_start);
  if (!broker.Start()) return failed("starting mosquitto");
  std::vector<std::unique_ptr<test::HubProgram>> hub_programs;
  for (int h = 0; h < hubs; ++h) {
    hub_programs.push_back(std::make_unique<test::HubProgram>(broker, postgres.Uri(kDatabase),
                                                              "hub-" + std::to_string(h + 1)));
    if (!hub_programs.back()->Start()) return failed("starting vtherapist-hub");
  }

  // The units in worker processes of kUnitsPerWorker each: libmosquitto's loop selects on its
  // sockets, and select takes no descriptor above 1023 (and units are separate machines anyway).
  for (int i = 0; i < units; ++i) result.resources += days[static_cast<size_t>(i)].size();
  const int workers = (units + kUnitsPerWorker - 1) / kUnitsPerWorker;
  int ready[2], go[2], done[2];
  if (pipe(ready) != 0 || pipe(go) != 0 || pipe(done) != 0) return failed("pipe");
  std::vector<pid_t> children;
  const double connect_start = Now();
  for (int w = 0; w < workers; ++w) {
    const int first = w * kUnitsPerWorker;
    const int last = std::min(units, first + kUnitsPerWorker);
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
      const bool ok = PublishSlice(run_dir, broker.port(), broker.Ca(), names, days, first, last,
                                   ready[1], go[0], limit_s);
      const char byte = ok ? 'D' : 'F';
      (void)!write(done[1], &byte, 1);
      _exit(ok ? 0 : 1);  // the parent's helpers (broker, database, hubs) are the parent's to end
    }
    children.push_back(pid);
  }
  const auto collect = [&](int fd) {
    int good = 0;
    for (int w = 0; w < workers; ++w) {
      char byte = 0;
      if (read(fd, &byte, 1) == 1 && (byte == 'R' || byte == 'D')) ++good;
    }
    return good == workers;
  };
  const bool connected = collect(ready[0]);
  result.connect_s = Now() - connect_start;
  const double start = Now();
  for (int w = 0; w < workers; ++w) (void)!write(go[1], connected ? "G" : "S", 1);
  const bool published = connected && collect(done[0]);
  result.ingest_s = Now() - start;
  for (pid_t child : children) waitpid(child, nullptr, 0);
  for (int fd : {ready[0], ready[1], go[0], go[1], done[0], done[1]}) close(fd);
  // A run that failed to publish still reads the memory and the hubs' counts: they say why.
  if (!published)
    std::fprintf(stderr, "fleet_scale: publishing failed (under %s)\n", run_dir.c_str());
  result.broker_mib = PeakRssMib(broker.pid());
  // max_queued_messages (the shipped 100,000) full for a hub: the broker drops and says so once.
  if (broker.Log().find("are being dropped") != std::string::npos) {
    std::fprintf(stderr, "fleet_scale: the broker dropped messages queued for a hub\n");
  }
  for (auto& hub : hub_programs) result.hub_mib.push_back(PeakRssMib(hub->pid()));
  const long long stored = postgres.Count(kDatabase, "SELECT count(*) FROM resources");
  // How long the hubs took to store it all (their commits' span), beside the time to the last
  // receipt.
  std::fprintf(stderr, "fleet_scale: %lld resources stored in %s s (received_at's span)\n", stored,
               postgres
                   .Query(kDatabase,
                          "SELECT round(extract(epoch FROM max(received_at) - "
                          "min(received_at))::numeric, 1) FROM resources")
                   .c_str());
  result.ok = published && stored == static_cast<long long>(result.resources);
  if (!result.ok) {
    std::fprintf(stderr, "fleet_scale: %lld resources in PostgreSQL, %zu sent\n", stored,
                 result.resources);
  }
  for (auto& hub : hub_programs) {
    hub->End(SIGTERM);
    const std::string log = hub->Log();
    const size_t stopping = log.rfind("stopping; ");
    if (stopping != std::string::npos) {
      std::fprintf(stderr, "fleet_scale: hub: %s", log.substr(stopping + 10).c_str());
    }
  }
  return result;
}

}  // namespace
}  // namespace vt::bench

int main(int argc, char** argv) {
  std::vector<int> unit_counts = {10, 100, 1000};
  std::vector<int> hub_counts = {1, 2};
  int sessions = 12;
  double limit_s = 900;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--units") {
      unit_counts = vt::bench::NumberList(argv[i + 1]);
    } else if (flag == "--hubs") {
      hub_counts = vt::bench::NumberList(argv[i + 1]);
    } else if (flag == "--sessions") {
      sessions = std::atoi(argv[i + 1]);
    } else if (flag == "--limit-s") {
      limit_s = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr,
                   "usage: fleet_scale [--units 10,100,1000] [--hubs 1,2] [--sessions 12] "
                   "[--limit-s 900]\n");
      return 64;
    }
  }
  // A connection per unit, in this process and in the broker (its child).
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) == 0) {
    files.rlim_cur = files.rlim_max;
    setrlimit(RLIMIT_NOFILE, &files);
  }
  const std::filesystem::path dir = vt::test::TempDir("fleet_scale");
  // The day, from the real daemon.
  vt::test::TestUnit day_unit;
  day_unit.sessions = sessions;
  day_unit.session_spacing_s = 7200;
  const std::string db = (dir / "day.db").string();
  std::fflush(stdout);
  if (!day_unit.Run(dir / "day", db)) return 1;
  auto day = vt::bench::ReadDay(db);
  if (!day) {
    std::fprintf(stderr, "fleet_scale: %s\n", day.error().Message().c_str());
    return 1;
  }
  const int max_units = *std::max_element(unit_counts.begin(), unit_counts.end());
  std::vector<vt::bench::Day> days;
  size_t bytes = 0;
  for (int i = 0; i < max_units; ++i) {
    days.push_back(
        vt::bench::EncodeDay(*day, {"clinic", "u" + std::to_string(i), vt::test::kTestSiteKey}));
    for (const std::string& payload : days.back().payloads) bytes += payload.size();
  }
  std::printf("a unit's day: %d sessions, %zu resources, %.0f KiB\n", sessions, days[0].size(),
              static_cast<double>(bytes) / max_units / 1024.0);
  std::printf(
      "| units | hubs | resources | connect s | ingest s | resources/s | broker peak MiB | "
      "hub peak MiB |\n|---|---|---|---|---|---|---|---|\n");
  // Before any fork: a child's freopen of stdout would write what is buffered again.
  std::fflush(stdout);
  bool ok = true;
  for (int hubs : hub_counts) {
    for (int units : unit_counts) {
      const vt::bench::RunResult r = vt::bench::Run(dir, units, hubs, days, limit_s);
      std::string hub_mib;
      for (double mib : r.hub_mib) {
        hub_mib += (hub_mib.empty() ? "" : " + ") + std::to_string(static_cast<int>(mib + 0.5));
      }
      std::printf("| %d | %d | %zu | %.1f | %.1f | %.0f | %.1f | %s |%s\n", r.units, r.hubs,
                  r.resources, r.connect_s, r.ingest_s,
                  r.ingest_s > 0 ? static_cast<double>(r.resources) / r.ingest_s : 0.0,
                  r.broker_mib, hub_mib.c_str(), r.ok ? "" : " FAILED");
      std::fflush(stdout);
      ok = ok && r.ok;
    }
  }
  std::error_code ignored;
  if (ok) std::filesystem::remove_all(dir, ignored);
  return ok ? 0 : 1;
}
