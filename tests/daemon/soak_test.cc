// The soak (issue #9): the real service on the virtual clock for hours of back-to-back sessions
// (two exercises each, a STOP now and then, START pressed every 10 s by the script), sampling
// resident memory (/proc/self/statm), SQLite's own heap (sqlite3_memory_used), open descriptors
// (/proc/self/fd) and the tick cost in segments. After the first segment (warm-up) the memory
// outside SQLite may grow by less than 1 MB, SQLite's stays within its page cache's bound, and
// the descriptor count may not change. SQLite's page cache (the default 2000 KiB of
// cache_size) fills as the database grows, over the first five hours here: RELIABILITY.md,
// "Soak".
//
// The suite runs 20 simulated minutes in four segments; the full soak is
//   VT_SOAK_HOURS=8 build/tests/daemon_tests --gtest_filter='Soak.*'
// (one-hour segments; about a minute of wall time here). The figures print as a table.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "daemon/core/service.h"
#include "daemon/store/session_store.h"
#include "service_fixture.h"
#include "test_support.h"

// GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address; clang answers __has_feature.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kBuiltWithAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kBuiltWithAddressSanitizer = true;
#else
constexpr bool kBuiltWithAddressSanitizer = false;
#endif
#else
constexpr bool kBuiltWithAddressSanitizer = false;
#endif

namespace vt::daemon {
namespace {

// Resident memory of this process, kB (/proc/self/statm's second field, in pages).
long ResidentKb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// Open file descriptors of this process (entries of /proc/self/fd, less the one reading it).
int OpenDescriptors() {
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  int n = 0;
  while (dirent* entry = readdir(dir)) {
    if (entry->d_name[0] != '.') ++n;
  }
  closedir(dir);
  return n - 1;
}

double SoakHours() {
  const char* hours = std::getenv("VT_SOAK_HOURS");
  const double h = hours != nullptr ? std::atof(hours) : 0.0;
  return h > 0 ? h : 20.0 / 60;
}

struct Segment {
  double end_h = 0;
  long rss_kb = 0;
  long sqlite_kb = 0;  // sqlite3_memory_used(): SQLite's heap, its page cache most of it
  int fds = 0;
  int sessions = 0;  // ended by the segment's end, in all
  double p50_us = 0, p99_us = 0, max_us = 0;
};

TEST(Soak, HoursOfSessionsKeepMemoryAndDescriptorsFlat) {
  const double hours = SoakHours();
  const int segments = hours >= 2 ? static_cast<int>(hours + 0.5) : 4;
  const double segment_s = hours * 3600 / segments;
  const auto ticks_per_segment = static_cast<int64_t>(segment_s * 30);

  // START every 10 s (ignored during a session), STOP every 137 s (a pause wherever it falls:
  // countdown, repetition, rest; the next START resumes).
  std::string script;
  char line[64];
  for (double t = 1; t < hours * 3600; t += 10) {
    std::snprintf(line, sizeof line, "%.1f start tap\n", t);
    script += line;
    if (static_cast<int>(t) % 137 < 10 && t > 10) {
      std::snprintf(line, sizeof line, "%.1f stop tap\n", t + 5);
      script += line;
    }
  }
  const auto dir = test::TempDir("soak");
  test::WriteText(dir / "buttons.txt", script);
  const std::string config_dir = vt::test::ConfigDir();
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 2\nrest_s = 3\ndone_s = 3\n"
      "[body_source]\nkind = \"simulated\"\npatient = \"" + config_dir + "/patients/healthy.toml\"\n"
      "[buttons]\nkind = \"scripted\"\nscript = \"" + (dir / "buttons.txt").string() + "\"\n"
      "[program]\nname = \"soak\"\nlibrary = \"" + config_dir + "/exercises\"\n"
      "[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\n"
      "hold_s = 1\nwait_s = 1\nrepetitions = 3\n"
      "[[program.exercise]]\nexercise = \"shoulder-scaption-right\"\n"
      "hold_s = 1\nwait_s = 1\nrepetitions = 3\n",
      segments * ticks_per_segment);

  std::vector<Segment> table;
  std::vector<double> costs;
  costs.reserve(static_cast<size_t>(ticks_per_segment) + 1);
  const double wall_start = StopwatchNow();
  {
    Service service(options, nullptr);
    for (int s = 0; s < segments; ++s) {
      costs.clear();
      for (int64_t t = 0; t < ticks_per_segment; ++t) {
        const double t0 = StopwatchNow();
        ASSERT_TRUE(service.Step());
        costs.push_back(StopwatchNow() - t0);
      }
      Segment segment;
      segment.end_h = (s + 1) * segment_s / 3600;
      segment.rss_kb = ResidentKb();
      segment.sqlite_kb = static_cast<long>(sqlite3_memory_used() / 1024);
      segment.fds = OpenDescriptors();
      segment.sessions = service.session().sessions_ended();
      std::sort(costs.begin(), costs.end());
      segment.p50_us = costs[costs.size() / 2] * 1e6;
      segment.p99_us = costs[costs.size() * 99 / 100] * 1e6;
      segment.max_us = costs.back() * 1e6;
      table.push_back(segment);
    }
    service.Run();  // every tick was run: only the shutdown
  }
  const double wall_s = StopwatchNow() - wall_start;

  std::printf("soak: %.2f simulated hours, %.0f s wall\n", hours, wall_s);
  std::printf("  %6s %9s %9s %4s %9s %8s %8s %8s\n", "hour", "RSS kB", "SQLite kB", "fds",
              "sessions", "p50 us", "p99 us", "max us");
  for (const Segment& s : table) {
    std::printf("  %6.2f %9ld %9ld %4d %9d %8.1f %8.1f %8.0f\n", s.end_h, s.rss_kb, s.sqlite_kb,
                s.fds, s.sessions, s.p50_us, s.p99_us, s.max_us);
  }
  const Segment& warm = table.front();
  const Segment& last = table.back();
  const long rss_growth_kb = last.rss_kb - warm.rss_kb;
  const long sqlite_growth_kb = last.sqlite_kb - warm.sqlite_kb;
  std::printf("  growth after the warm-up: RSS %ld kB, of which SQLite %ld kB\n", rss_growth_kb,
              sqlite_growth_kb);
  // AddressSanitizer keeps freed memory in quarantine (up to 256 MB), so RSS grows by design
  // there; the sanitizer build checks for leaks instead, and the normal build checks RSS.
  if (!kBuiltWithAddressSanitizer) {
    EXPECT_LT(rss_growth_kb, 1024) << "the process grew after the warm-up";
  }
  // The page cache's bound (the store's cache_size -256: 256 KiB) and SQLite's other
  // allocations.
  EXPECT_LT(last.sqlite_kb, 1024) << "SQLite's heap is past its page cache's bound";
  for (const Segment& s : table) EXPECT_EQ(s.fds, warm.fds) << "at hour " << s.end_h;
  // Sessions ran back to back all along: about one a minute.
  EXPECT_GT(last.sessions, static_cast<int>(hours * 60 * 0.5));
  EXPECT_GT(last.sessions - warm.sessions, static_cast<int>((hours - warm.end_h) * 60 * 0.5));

  // Every session ended; the completed ones have both exercises, three repetitions each.
  auto store = SessionStore::Open(options.db_path);
  ASSERT_TRUE(store.ok());
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok());
  int completed = 0;
  for (const StoredSession& s : *sessions) {
    ASSERT_TRUE(s.end.has_value()) << "session " << s.id;
    if (s.end->status != SessionStatus::kCompleted) continue;
    ++completed;
    auto exercises = store->Exercises(s.id);
    ASSERT_TRUE(exercises.ok());
    ASSERT_EQ(exercises->size(), 2u) << "session " << s.id;
    for (const auto& e : *exercises) {
      auto reps = store->Repetitions(e.id);
      ASSERT_TRUE(reps.ok());
      EXPECT_EQ(reps->size(), 3u) << "session " << s.id << " " << e.record.name;
    }
  }
  EXPECT_GT(completed, static_cast<int>(sessions->size()) / 2);
  std::error_code error;
  std::printf("  %zu sessions, %d completed; database %.1f MB\n", sessions->size(), completed,
              static_cast<double>(std::filesystem::file_size(options.db_path, error)) / 1e6);
  RecordProperty("wall_s", std::to_string(wall_s));
  RecordProperty("rss_growth_kb", std::to_string(rss_growth_kb));
}

}  // namespace
}  // namespace vt::daemon
