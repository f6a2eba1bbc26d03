// A real unit for the fleet's tests: vtherapistd on the virtual clock (a simulated patient, START
// pressed once per session by a script, the shipped exercise library) with [uplink] enabled, so
// its session database holds real sessions and their FHIR resources in the outbox, exactly as a
// unit in the field writes them. Then what the hub needs of it: its outbox rows, and the
// vtherapist-uplink program that sends them.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/fleet/fleet_identity.h"
#include "daemon/store/session_store.h"
#include "test_paths.h"

namespace vt::test {

// The site's secret of every test unit (config: pseudonym_key_file).
inline constexpr const char* kTestSiteKey = "a site secret of 32 bytes, really";

struct TestUnit {
  std::string site = "clinic";
  std::string unit = "unit-a";  // its certificate's CN (test_broker.h has unit-a and unit-b)
  std::string patient = "p-1";
  std::string patient_profile = "healthy";  // a file of config/patients
  int sessions = 1;
  // Seconds of the virtual clock between two sessions' START presses: a session of the program
  // below takes about 80 s of it.
  double session_spacing_s = 120;
  int seed = 1;
  // Where its uplink sends (the broker's port and certificates; the daemon only checks that they
  // are named).
  int broker_port = 8883;
  std::string ca_file = "ca.pem", cert_file = "unit.pem", key_file = "unit.key";
  // [uplink] receipt_wait_s: how long its uplink waits for the hub's receipts before it offers
  // a row again.
  int receipt_wait_s = 30;

  daemon::fleet::FleetIdentity Identity() const { return {site, unit, kTestSiteKey}; }

  // Writes the unit's configuration, program and button script into `dir` (made when missing)
  // and returns the configuration's path.
  std::filesystem::path WriteConfig(const std::filesystem::path& dir) const {
    namespace fs = std::filesystem;
    fs::create_directories(dir);
    const std::string config_dir = ConfigDir();
    {
      std::ofstream buttons(dir / "buttons.txt");
      for (int s = 0; s < sessions; ++s) buttons << 1.0 + s * session_spacing_s << " start tap\n";
    }
    std::ofstream(dir / "site.key") << kTestSiteKey;
    // Two exercises, the second with a bent-elbow constraint check, so repetitions carry checks
    // and adaptation changes.
    std::ofstream(dir / "program.toml")
        << "patient_id = \"" << patient << "\"\nname = \"Shoulder week 3\"\nlibrary = \""
        << config_dir << "/exercises\"\n"
        << "[[exercise]]\nexercise = \"shoulder-abduction-right\"\namplitude = 0.9\nhold_s = 1\n"
        << "wait_s = 2\nspeed = 1.2\nrepetitions = 4\n"
        << "[[exercise]]\nexercise = \"shoulder-scaption-right\"\namplitude = 0.8\nhold_s = 0.5\n"
        << "wait_s = 1\nspeed = 1.5\nrepetitions = 3\n";
    const fs::path config = dir / "vtherapist.toml";
    std::ofstream(config) << "[loop]\nrate_hz = 30\n"
                          << "[session]\ncountdown_s = 1\nrest_s = 2\ndone_s = 2\n"
                          << "[body_source]\nkind = \"simulated\"\npatient = \"" << config_dir
                          << "/patients/" << patient_profile << ".toml\"\nseed = " << seed << "\n"
                          << "[buttons]\nkind = \"scripted\"\nscript = \"buttons.txt\"\n"
                          << "[voice]\nenabled = false\n"
                          << "[program]\nfile = \"program.toml\"\n"
                          << "[uplink]\nenabled = true\nbroker_host = \"localhost\"\n"
                          << "broker_port = " << broker_port << "\nca_file = \"" << ca_file
                          << "\"\ncert_file = \"" << cert_file << "\"\nkey_file = \"" << key_file
                          << "\"\nsite_id = \"" << site << "\"\nunit_id = \"" << unit << "\"\n"
                          << "pseudonym_key_file = \"site.key\"\nreceipt_wait_s = "
                          << receipt_wait_s << "\n";
    return config;
  }

  // Runs vtherapistd on `db` (made or added to) for every session and a little more; false,
  // with a failure recorded, when it fails.
  bool Run(const std::filesystem::path& dir, const std::string& db) const {
    const std::filesystem::path config = WriteConfig(dir);
    const long ticks = static_cast<long>(30 * (sessions * session_spacing_s + 10));
    const std::string log = (dir / "vtherapistd.log").string();
    const std::string command = DaemonBinary() + " --config '" + config.string() +
                                "' --clock virtual --max-ticks " + std::to_string(ticks) +
                                " --db '" + db + "' >/dev/null 2>'" + log + "'";
    if (std::system(command.c_str()) == 0) return true;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    ADD_FAILURE() << command << " failed:\n" << text.str();
    return false;
  }

  // "vtherapist/<site>/<unit>/results".
  std::string Topic() const { return "vtherapist/" + site + "/" + unit + "/results"; }
};

// Every row of the outbox of the session database `db`, oldest first.
inline std::vector<daemon::OutboxRow> OutboxRows(const std::string& db) {
  auto store = daemon::SessionStore::OpenReadOnly(db);
  if (!store) {
    ADD_FAILURE() << store.error().Message();
    return {};
  }
  std::vector<daemon::OutboxRow> out;
  for (int64_t after = 0;;) {
    auto rows = store->OutboxAfter(after, 1000);
    if (!rows) {
      ADD_FAILURE() << rows.error().Message();
      return out;
    }
    if (rows->empty()) return out;
    after = rows->back().seq;
    for (daemon::OutboxRow& row : *rows) out.push_back(std::move(row));
  }
}

}  // namespace vt::test
