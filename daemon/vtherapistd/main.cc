// vtherapistd: the appliance's service (DESIGN.md, "Command-line contracts"):
//   vtherapistd --config FILE [--max-ticks N] [--clock virtual] [--db PATH]
// Prints the sessions it stored as JSON on standard output when it stops; messages go to
// standard error (the journal under systemd). Exit statuses follow sysexits: 64 usage, 78 a bad
// configuration, 73 the database cannot be opened, 69 a device cannot be used, 71 signals.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "daemon/core/service.h"
#include "daemon/core/signal_watch.h"

int main(int argc, char** argv) {
  CLI::App app{"vtherapistd: the virtual physical-therapist appliance's service"};
  app.set_version_flag("--version", VT_VERSION);
  vt::daemon::ServiceOptions options;
  options.config_path = "/etc/vtherapist/vtherapist.toml";
  std::string clock = "monotonic";
  app.add_option("--config", options.config_path,
                 "configuration file (default /etc/vtherapist/vtherapist.toml)");
  app.add_option("--max-ticks", options.max_ticks, "stop by itself after N ticks (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--clock", clock,
                 "monotonic (default), or virtual: the same loop as fast as possible on "
                 "simulated time")
      ->check(CLI::IsMember({"monotonic", "virtual"}));
  app.add_option("--db", options.db_path, "session database (overrides [store] database)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 64;
  }
  options.clock = clock == "virtual" ? vt::daemon::ClockKind::kVirtual
                                     : vt::daemon::ClockKind::kMonotonic;

  // Signals are blocked before anything else runs, so none is lost or kills the process.
  auto signals = vt::daemon::SignalWatch::Create();
  if (!signals) {
    std::fprintf(stderr, "vtherapistd: %s\n", signals.error().Message().c_str());
    return vt::daemon::kExitOsErr;
  }
  try {
    vt::daemon::Service service(options, &*signals);
    const int status = service.Run();
    std::cout << service.SummaryJson() << "\n";
    return status;
  } catch (const vt::daemon::StartupError& e) {
    std::fprintf(stderr, "vtherapistd: %s\n", e.what());
    return e.exit_status();
  }
}
