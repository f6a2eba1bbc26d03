// What the configuration harnesses share: range checks of a loaded value and of the sections a
// program entry holds (the ranges config/daemon_config.h and config/patient_profile_file.h list),
// and the scratch library folder the files under test name.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "config/daemon_config.h"
#include "fuzz_support.h"
#include "test_paths.h"

namespace vt::fuzz {

// Whether lo <= value <= hi (open ends where `lo_open` / `hi_open`), NaN never.
inline bool InRange(double value, double lo, double hi, bool lo_open = false,
                    bool hi_open = false) {
  if (!std::isfinite(value)) return false;
  return (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
}

#define VT_FUZZ_RANGE(value, ...) \
  VT_FUZZ_CHECK(::vt::fuzz::InRange((value), __VA_ARGS__), #value " = " + std::to_string(value))

// A loaded file's errors: the one returned is the first of `all`, and every one says why.
inline void CheckErrors(const Error& first, const std::vector<Error>& all) {
  VT_FUZZ_CHECK(!all.empty(), "error returned but none listed: " + first.Message());
  VT_FUZZ_CHECK(all.front().Message() == first.Message(),
                "returned " + first.Message() + ", listed first " + all.front().Message());
  for (const auto& error : all) {
    VT_FUZZ_CHECK(!error.file.empty() && !error.reason.empty(), error.Message());
    VT_FUZZ_CHECK(error.line >= 0, error.Message());
  }
}

inline void CheckProgramExercise(const config::ProgramExercise& e) {
  VT_FUZZ_CHECK(!e.entry.title.empty() && e.entry.title.size() <= 200, e.entry.title);
  VT_FUZZ_CHECK(std::filesystem::exists(e.entry.demonstration), e.entry.demonstration);
  VT_FUZZ_RANGE(e.entry.correction_percent, 0, 100);
  VT_FUZZ_CHECK(e.sets >= 1 && e.sets <= 20, std::to_string(e.sets));
  const auto& p = e.prescription;
  VT_FUZZ_RANGE(p.amplitude, 0, 1, true);
  VT_FUZZ_RANGE(p.hold_s, 0, 60);
  VT_FUZZ_RANGE(p.wait_s, 0, 300);
  VT_FUZZ_RANGE(p.speed, 0.1, 3);
  VT_FUZZ_CHECK(p.repetitions >= 1 && p.repetitions <= 100, std::to_string(p.repetitions));
  const auto& c = e.compliance;
  VT_FUZZ_RANGE(c.reaction_time_s, 0, 5);
  VT_FUZZ_RANGE(c.hold_tolerance_m, 0, 1, true);
  VT_FUZZ_RANGE(c.constraint_tolerance_m, 0, 1, true);
  VT_FUZZ_RANGE(c.constraint_min_duration_s, 0, 10);
  VT_FUZZ_RANGE(c.score_distance_m, 0, 2, true);
  const auto& a = e.adaptation;
  VT_FUZZ_RANGE(a.amplitude.compliance_m, 0, 1, true);
  VT_FUZZ_RANGE(a.amplitude.min_fraction, 0, 1, true);
  VT_FUZZ_RANGE(a.amplitude.max_step_down, 0, 1);
  VT_FUZZ_RANGE(a.amplitude.step_up, 0, 1);
  VT_FUZZ_RANGE(a.hold.threshold_m, 0, 1, true);
  VT_FUZZ_RANGE(a.hold.shorten_factor, 0, 1, true);
  VT_FUZZ_RANGE(a.hold.min_fraction, 0, 1);
  VT_FUZZ_RANGE(a.hold.step_up, 0, 1);
  VT_FUZZ_RANGE(a.speed.threshold_m, 0, 1, true);
  VT_FUZZ_RANGE(a.speed.step_down, 0, 1);
  VT_FUZZ_RANGE(a.speed.min_fraction, 0, 1, true);
  VT_FUZZ_RANGE(a.speed.step_up, 0, 1);
  VT_FUZZ_RANGE(a.wait.good_performance, 0, 1);
  VT_FUZZ_RANGE(a.wait.poor_performance, 0, a.wait.good_performance);
  VT_FUZZ_RANGE(a.wait.step_s, 0, 60);
  VT_FUZZ_RANGE(a.wait.min_s, 0, 600);
  VT_FUZZ_RANGE(a.wait.max_s, a.wait.min_s, 600);
}

inline void CheckDaemonConfig(const config::DaemonConfig& c) {
  VT_FUZZ_RANGE(c.loop.rate_hz, 1, 240);
  VT_FUZZ_RANGE(c.session.countdown_s, 0, 60);
  VT_FUZZ_RANGE(c.session.rest_s, 0, 600);
  VT_FUZZ_RANGE(c.session.done_s, 0, 600);
  VT_FUZZ_CHECK(!c.session.patient_id.empty() && c.session.patient_id.size() <= 64,
                c.session.patient_id);
  VT_FUZZ_CHECK(c.render.width >= 16 && c.render.width <= 7680, std::to_string(c.render.width));
  VT_FUZZ_CHECK(c.render.height >= 16 && c.render.height <= 4320, std::to_string(c.render.height));
  VT_FUZZ_CHECK(c.render.every_n_ticks >= 1 && c.render.every_n_ticks <= 1000, "every_n_ticks");
  if (c.buttons.kind == config::ButtonsKind::kGpiod) {
    VT_FUZZ_CHECK(c.buttons.debounce_ms >= 1 && c.buttons.debounce_ms <= 500, "debounce_ms");
    VT_FUZZ_CHECK(
        c.buttons.long_press_ms > c.buttons.debounce_ms && c.buttons.long_press_ms <= 60000,
        "long_press_ms");
    VT_FUZZ_CHECK(!(c.buttons.start_line == c.buttons.stop_line), "start and stop lines equal");
  }
  if (c.body_source.kind == config::BodySourceKind::kReplay) {
    VT_FUZZ_CHECK(std::filesystem::exists(c.body_source.file), c.body_source.file);
  }
  VT_FUZZ_CHECK(!c.program.name.empty() && c.program.name.size() <= 200, c.program.name);
  VT_FUZZ_CHECK(!c.program.exercises.empty(), "a program without exercises");
  for (const auto& exercise : c.program.exercises) CheckProgramExercise(exercise);
}

// A folder holding the shipped library, patients and button scripts (links to config/), where a
// harness writes the file under test, so its relative paths resolve as in the shipped tree.
inline const std::filesystem::path& ConfigScratch() {
  static const std::filesystem::path dir = [] {
    const auto path = ScratchDir() / "config";
    std::filesystem::create_directories(path);
    for (const char* name : {"exercises", "patients", "buttons"}) {
      std::error_code ec;
      std::filesystem::create_directory_symlink(std::filesystem::path(vt::test::ConfigDir()) / name,
                                                path / name, ec);
    }
    return path;
  }();
  return dir;
}

}  // namespace vt::fuzz
