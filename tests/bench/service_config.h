// The configuration the daemon benchmarks run: the shipped exercise and a healthy simulated
// patient, started at once, with enough repetitions that every tick measured is in an exercise.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "test_paths.h"

namespace vt::bench {

inline std::string WriteLongSessionConfig() {
  const std::string config_dir = vt::test::ConfigDir();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vt_bench_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "long-session.toml").string();
  std::ofstream(path) << "[session]\ncountdown_s = 0\nauto_start = true\n"
                         "[body_source]\nkind = \"simulated\"\npatient = \""
                      << config_dir << "/patients/healthy.toml\"\n"
                      << "[program]\nname = \"long\"\nlibrary = \"" << config_dir
                      << "/exercises\"\n[[program.exercise]]\n"
                         "exercise = \"shoulder-abduction-right\"\n"
                         "amplitude = 0.9\nhold_s = 2\nwait_s = 3\nsets = 20\nrepetitions = 100\n";
  return path;
}

inline std::string BenchDatabase() {
  return (std::filesystem::temp_directory_path() /
          ("vt_bench_" + std::to_string(getpid())) / "sessions.db")
      .string();
}

}  // namespace vt::bench
