// What Google Benchmark cannot measure about the daemon's loop (issue #5):
// 1. tick-start jitter at 30 Hz on the real monotonic clock while another thread keeps the other
//    core busy (goal p99 <= 2 ms): how late each tick starts after its absolute deadline;
// 2. resident memory over a long session (the virtual clock runs the same ticks, so ten minutes
//    of session take seconds): RSS after start-up, after 1 minute and at the end.
// Usage: loop_timing [--seconds S] [--rss-minutes M]   (defaults 60 and 10)
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "daemon/core/service.h"
#include "service_config.h"

namespace {

using vt::daemon::ClockKind;
using vt::daemon::Service;
using vt::daemon::ServiceOptions;
using vt::daemon::Stage;

// VmRSS of this process, kB.
long ResidentKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return -1;
}

ServiceOptions Options(ClockKind clock) {
  ServiceOptions options;
  options.config_path = vt::bench::WriteLongSessionConfig();
  options.db_path = vt::bench::BenchDatabase();
  options.clock = clock;
  std::remove(options.db_path.c_str());
  return options;
}

void Jitter(double seconds) {
  ServiceOptions options = Options(ClockKind::kMonotonic);
  options.max_ticks = static_cast<int64_t>(seconds * 30);
  Service service(options, nullptr);
  std::atomic<bool> stop{false};
  std::thread busy([&] {
    volatile unsigned long spin = 0;
    while (!stop.load(std::memory_order_relaxed)) spin = spin + 1;
  });
  service.Run();
  stop = true;
  busy.join();
  const auto jitter = service.timings().Summary(Stage::kStartJitter);
  const auto tick = service.timings().Summary(Stage::kTick);
  std::printf("real clock, 30 Hz, %.0f s, other core busy: %lld ticks, overruns %lld (%lld periods skipped)\n",
              seconds, static_cast<long long>(service.ticks()),
              static_cast<long long>(service.schedule().overruns),
              static_cast<long long>(service.schedule().skipped_periods));
  std::printf("  tick-start jitter: p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", jitter.p50_s * 1e3,
              jitter.p99_s * 1e3, jitter.max_s * 1e3);
  std::printf("  tick cost:         p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", tick.p50_s * 1e3,
              tick.p99_s * 1e3, tick.max_s * 1e3);
}

void Memory(double minutes) {
  const long before = ResidentKb();
  ServiceOptions options = Options(ClockKind::kVirtual);
  Service service(options, nullptr);
  const long started = ResidentKb();
  const auto total = static_cast<int64_t>(minutes * 60 * 30);
  long after_minute = started;
  for (int64_t t = 0; t < total && service.Step(); ++t) {
    if (t == 60 * 30) after_minute = ResidentKb();
  }
  const long end = ResidentKb();
  std::printf("virtual clock, %.1f min of session (%lld ticks, state %s):\n", minutes,
              static_cast<long long>(service.ticks()),
              std::string(vt::daemon::SessionStateName(service.session().state())).c_str());
  std::printf("  RSS: %ld kB before start-up, %ld kB started, %ld kB after 1 min, %ld kB at the end\n",
              before, started, after_minute, end);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60, rss_minutes = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--rss-minutes") == 0) rss_minutes = std::atof(argv[i + 1]);
  }
  Jitter(seconds);
  Memory(rss_minutes);
  return 0;
}
