// Helpers for the tests that run the service in-process: a configuration on the virtual clock
// with the shipped exercise, and a real recording with the demonstrator standing still before
// and after it.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "daemon/core/service.h"
#include "daemon_process.h"
#include "motion/skeleton_stream.h"
#include "test_support.h"

namespace vt::daemon::test_fixture {

// A [program] of the shipped abduction exercise with `exercise_keys` added to its table
// ("hold_s = 1\nrepetitions = 2\n").
// The [render] line that draws the avatars from the shipped bodies (a test's own folder has none).
inline std::string ShippedBodies() { return "bodies = \"" + vt::test::ConfigDir() + "/bodies\"\n"; }

inline std::string ShippedProgram(const std::string& exercise_keys = "") {
  return "[program]\nname = \"test\"\nlibrary = \"" + vt::test::ConfigDir() +
         "/exercises\"\n[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\n" +
         exercise_keys;
}

// Writes `config_text` as `dir`/service.toml and returns options that run it on the virtual
// clock for `max_ticks` (0: until stopped) with its database in `dir`.
inline ServiceOptions VirtualService(const std::filesystem::path& dir,
                                     const std::string& config_text, int64_t max_ticks) {
  test::WriteText(dir / "service.toml", config_text);
  ServiceOptions options;
  options.config_path = (dir / "service.toml").string();
  options.db_path = (dir / "s.db").string();
  options.clock = ClockKind::kVirtual;
  options.max_ticks = max_ticks;
  return options;
}

// `in` with `before_s` of its first frame before it and `after_s` of its last after it, at
// 30 Hz: a demonstrator who stands still, shows the exercise, and stands still again.
inline motion::SkeletonStream WithRestAround(const motion::SkeletonStream& in, double before_s,
                                             double after_s) {
  motion::SkeletonStream out = in;
  out.times.clear();
  out.positions.clear();
  out.tracked.clear();
  auto copy = [&](int frame, double t) {
    out.times.push_back(t);
    for (int j = 0; j < in.joint_count(); ++j) {
      out.positions.push_back(in.position(frame, j));
      out.tracked.push_back(in.is_tracked(frame, j) ? 1 : 0);
    }
  };
  const double dt = 1.0 / 30;
  const int before = static_cast<int>(std::lround(before_s * 30));
  const int after = static_cast<int>(std::lround(after_s * 30));
  for (int i = 0; i < before; ++i) copy(0, i * dt);
  const double start = before * dt;
  for (int f = 0; f < in.frame_count(); ++f) copy(f, start + in.times[f] - in.times[0]);
  const double end = out.times.back();
  for (int i = 1; i <= after; ++i) copy(in.frame_count() - 1, end + i * dt);
  return out;
}

}  // namespace vt::daemon::test_fixture
