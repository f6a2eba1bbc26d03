// The daemon's loop, one tick without rendering (issue #5: goal <= 1 ms): capture from the
// simulated patient, compliance metrics, adaptation at repetition ends (with the SQLite commit
// of each repetition), pose playback, watchdog and status. The virtual clock makes the sleep a
// jump, so the benchmark measures the tick's own work.
#include <benchmark/benchmark.h>

#include "daemon/core/service.h"
#include "service_config.h"

namespace vt::daemon {
namespace {

void BM_ServiceTickNoRender(benchmark::State& state) {
  ServiceOptions options;
  options.config_path = bench::WriteLongSessionConfig();
  options.db_path = bench::BenchDatabase();
  options.clock = ClockKind::kVirtual;
  std::remove(options.db_path.c_str());
  Service service(options, nullptr);
  for (auto _ : state) {
    if (!service.Step()) {
      state.SkipWithError("the loop stopped");
      break;
    }
  }
  state.counters["in_exercise"] = service.session().state() == SessionState::kExercise;
}
BENCHMARK(BM_ServiceTickNoRender)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vt::daemon
